// cutfold serve: the page. Plain JavaScript, no library: the form comes from
// /api/schema, everything shown comes from /api/build and /api/sweep, and
// the settings live in the address (?template=…&set=key=value&…).
"use strict";

const $ = (id) => document.getElementById(id);
const state = {
  template: null, profile: "plain", dxf: "r2000",
  sets: new Map(),          // key -> value text, as after --set key=
  schema: null, svg: "", design: "", built: null,
  busy: false, again: false, changedAt: 0,
  yaw: -0.6, pitch: 0.9, faces: [],
};
window.cutfoldState = state;

function query() {
  const q = new URLSearchParams();
  q.set("template", state.template);
  if (state.profile !== "plain") q.set("profile", state.profile);
  if (state.dxf !== "r2000") q.set("dxf_version", state.dxf);
  for (const [k, v] of state.sets) q.append("set", k + "=" + v);
  return q.toString();
}

function body() {
  return JSON.stringify({
    template: state.template, profile: state.profile, dxf_version: state.dxf,
    set: [...state.sets].map(([k, v]) => k + "=" + v),
  });
}

async function post(path) {
  const r = await fetch(path, { method: "POST", headers: { "content-type": "application/json" }, body: body() });
  const v = await r.json();
  return { ok: r.ok, v };
}

function el(tag, attrs, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "class") e.className = v; else e.setAttribute(k, v);
  }
  for (const k of kids) e.append(k);
  return e;
}

function fmt(v) { return v === null || v === undefined ? "" : String(v); }

// Slider span: the allowed range, or around the default when that range
// spans orders of magnitude (a 0.001..10000 Ω slider helps nobody).
function sliderSpan(k) {
  let lo = k.min, hi = k.max;
  const d = typeof k.value === "number" ? k.value : null;
  if (lo === undefined || hi === undefined) {
    if (d === null) return null;
    lo = d - Math.max(Math.abs(d), 1); hi = d + Math.max(Math.abs(d), 1);
  }
  if (d !== null && d !== 0 && (hi - lo) > 20 * Math.abs(d)) {
    lo = Math.max(lo, d - 2 * Math.abs(d)); hi = Math.min(hi, d + 2 * Math.abs(d));
  }
  return [lo, hi];
}

function field(k) {
  const id = "f-" + k.key;
  const wrap = el("div", { class: "field", "data-key": k.key });
  const unit = k.unit ? " " + k.unit : "";
  const range = k.min !== undefined ? `${k.min} to ${k.max}${unit}` : (k.unit ? k.unit : "");
  wrap.append(el("label", { for: id }, k.key.split(".").slice(1).join(".") || k.key));
  const meta = el("div", { class: "meta" },
    (range ? range + " · " : "") + "default " + (k.value === null ? "from the model" : JSON.stringify(k.value)));
  const row = el("div", { class: "row" });
  let input;
  if (k.type === "number") {
    input = el("input", { type: "number", id, step: "any", name: k.key });
    if (k.value !== null) input.value = fmt(k.value); else input.placeholder = "model";
    const span = sliderSpan(k);
    if (span) {
      const s = el("input", { type: "range", min: span[0], max: span[1], step: (span[1] - span[0]) / 1000, "aria-label": k.key + " slider" });
      s.value = k.value === null ? (span[0] + span[1]) / 2 : k.value;
      s.addEventListener("input", () => { input.value = +(+s.value).toPrecision(6); changed(k, input.value); });
      input.addEventListener("input", () => { if (input.value !== "") s.value = input.value; });
      input.slider = s;
      row.append(s);
    }
    input.addEventListener("input", () => changed(k, input.value));
  } else if (k.type === "bool") {
    input = el("input", { type: "checkbox", id, name: k.key });
    input.checked = !!k.value;
    input.addEventListener("change", () => changed(k, input.checked ? "true" : "false"));
  } else if (k.type === "choice") {
    input = el("select", { id, name: k.key });
    for (const c of k.choices) input.append(el("option", { value: c }, c));
    input.value = k.value;
    input.addEventListener("change", () => changed(k, input.value));
  } else if (k.type === "text") {
    input = el("input", { type: "text", id, name: k.key });
    input.value = fmt(k.value);
    input.addEventListener("input", () => changed(k, input.value));
  } else {
    input = el("code", { id }, typeof k.value === "string" ? k.value : JSON.stringify(k.value));
  }
  row.append(input);
  wrap.append(row, meta, el("div", { class: "err", id: "err-" + k.key }));
  return wrap;
}

function setText(k, raw) {
  // Text values go in as TOML strings; numbers and booleans as typed.
  return k.type === "text" || k.type === "choice" ? JSON.stringify(raw) : raw.trim();
}

function changed(k, raw) {
  const w = document.querySelector(`.field[data-key="${CSS.escape(k.key)}"]`);
  const isDefault = raw === "" ? true : (k.type === "number" ? (+raw === k.value && raw.trim() !== "") : raw === fmt(k.value));
  if (isDefault && !(k.type === "number" && raw !== "" && isNaN(+raw))) state.sets.delete(k.key);
  else state.sets.set(k.key, setText(k, raw));
  if (w) w.classList.toggle("changed", state.sets.has(k.key));
  schedule();
}

function buildForm() {
  const form = $("form");
  form.replaceChildren();
  const groups = new Map();
  for (const k of state.schema.keys) {
    const parts = k.key.split(".");
    const g = parts[0] === "parts" ? "parts." + parts[1] : parts[0];
    if (!groups.has(g)) groups.set(g, []);
    groups.get(g).push(k);
  }
  const order = ["supply", "actuator", "environment", "model", "beam", "material", "design"];
  const names = [...groups.keys()].sort((a, b) => {
    const ia = order.indexOf(a), ib = order.indexOf(b);
    return (ia < 0 ? 99 : ia) - (ib < 0 ? 99 : ib) || a.localeCompare(b);
  });
  for (const g of names) {
    const fs = el("fieldset", {}, el("legend", {}, g));
    for (const k of groups.get(g)) {
      const f = field(k);
      if (g.startsWith("parts.")) f.querySelector("label").textContent = k.key.split(".").slice(2).join(".");
      fs.append(f);
    }
    form.append(fs);
  }
  // Values from the address.
  for (const [key, v] of state.sets) {
    const input = $("f-" + key);
    if (!input) continue;
    let shown = v;
    if (shown.startsWith('"')) { try { shown = JSON.parse(shown); } catch (_) { /* as typed */ } }
    if (input.type === "checkbox") input.checked = shown === "true";
    else input.value = shown;
    if (input.slider) input.slider.value = shown;
    const w = input.closest(".field");
    if (w) w.classList.add("changed");
  }
}

function schedule() {
  state.changedAt = performance.now();
  history.replaceState(null, "", "?" + query());
  if (state.busy) { state.again = true; return; }
  update();
}

function clearErrors() {
  for (const e of document.querySelectorAll(".err")) e.textContent = "";
  for (const e of document.querySelectorAll(".field.bad")) e.classList.remove("bad");
}

function showError(v) {
  const key = v.key;
  let box = key ? $("err-" + key) : null;
  if (!box) box = $("err-global");
  box.textContent = v.error;
  const w = box.closest(".field");
  if (w) w.classList.add("bad");
}

async function update() {
  state.busy = true;
  const started = state.changedAt || performance.now();
  try {
    const { ok, v } = await post("/api/build");
    clearErrors();
    if (!ok) { showError(v); return; }
    state.built = v;
    showBuild(v);
    $("timing").textContent = `updated in ${Math.round(performance.now() - started)} ms`;
    document.body.dataset.updated = String(Date.now());
    const s = await post("/api/sweep");
    if (s.ok) drawPlot(s.v);
  } catch (e) {
    $("err-global").textContent = "the server did not answer: " + e;
  } finally {
    state.busy = false;
    if (state.again) { state.again = false; update(); }
  }
}

function showBuild(v) {
  const p = v.prediction;
  $("prediction").classList.toggle("no", !p.oscillates);
  const delay = v.headline.startsWith("predicted delay");
  $("period").textContent = p.t_osc_s === null ? "will not oscillate"
    : `${delay ? "delay" : "T"} = ${p.t_osc_s.toFixed(3)} s`;
  $("headline").textContent = v.headline;
  $("reasons").replaceChildren(...p.reasons.concat(p.warnings.map((w) => "note: " + w)).map((r) => el("li", {}, r)));
  const dl = $("numbers");
  dl.replaceChildren();
  const add = (k, val) => { if (val !== null && val !== undefined) dl.append(el("dt", {}, k), el("dd", {}, val)); };
  add("supply current", p.current_a.toFixed(3) + " A");
  add("threshold current", p.i_min_a === null ? "none (not bistable)" : p.i_min_a.toFixed(4) + " A");
  if (p.window_a) add("operating window", `${p.window_a[0].toFixed(3)} to ${p.window_a[1] === null ? "20+" : p.window_a[1].toFixed(3)} A`);
  if (p.half_periods_s) add("half-periods", p.half_periods_s.map((t) => t.toFixed(3)).join(" s, ") + " s");
  add("cooling time", p.t_cool_s.toFixed(3) + " s" + (p.cooling_ok ? "" : " (longer than a half-period)"));
  if (p.stall) {
    add("reset margin", `${p.stall.margin_n.toFixed(4)} N (reset force ${p.stall.reset_force_n.toFixed(4)} N, leftover ${p.stall.leftover_force_n.toFixed(4)} N)`);
    add("stalls above", p.stall.i_stall_a === null ? "20+ A" : p.stall.i_stall_a.toFixed(4) + " A");
  }
  for (const [k, val] of Object.entries(p)) {
    // Fields the model adds later (e.g. a tolerance band) show as they are.
    if (["model", "current_a", "t_osc_s", "half_periods_s", "duty_cycle", "i_min_a", "oscillates", "reasons", "warnings",
      "limit", "t_osc_eq2_s", "t_osc_leftover_s", "t_cool_s", "cooling_ok", "stall", "window_a"].includes(k)) continue;
    add(k.replaceAll("_", " "), typeof val === "object" ? JSON.stringify(val) : String(val));
  }
  if (v.svg !== null) {
    state.svg = v.svg;
    const img = $("sheet-img");
    if (img.src.startsWith("blob:")) URL.revokeObjectURL(img.src);
    // Shown with readable strokes and annotation colour; the file itself
    // (the download) keeps the profile's hairlines.
    const shown = v.svg.replace(/stroke-width="[^"]*"/g, 'stroke-width="0.3"').replace(/#FFFF00/gi, "#A07800");
    img.src = URL.createObjectURL(new Blob([shown], { type: "image/svg+xml" }));
    const doc = new DOMParser().parseFromString(v.svg, "image/svg+xml");
    const vb = doc.documentElement.getAttribute("viewBox");
    const marks = $("sheet-marks");
    marks.setAttribute("viewBox", vb);
    marks.replaceChildren();
    for (const f of v.findings) {
      const c = document.createElementNS("http://www.w3.org/2000/svg", "circle");
      c.setAttribute("cx", f.svg_xy_mm[0]); c.setAttribute("cy", f.svg_xy_mm[1]); c.setAttribute("r", 3);
      c.setAttribute("fill", "none"); c.setAttribute("stroke-width", 0.8);
      c.setAttribute("stroke", f.finding.severity === "error" ? "#d00" : "#e90");
      marks.append(c);
    }
  }
  $("findings").replaceChildren(...(v.findings.length ? v.findings.map((f) => el("li", { class: f.finding.severity }, f.text))
    : [el("li", {}, "no findings")]));
  if (v.gate) $("findings").prepend(el("li", { class: "error" }, v.gate));
  state.design = v.design;
  downloads();
  state.faces = v.folded.faces;
  drawFolded();
}

function downloads() {
  const nav = $("downloads");
  nav.replaceChildren();
  for (const ext of ["svg", "dxf", "fold", "png", "json", "obj", "md"]) {
    const name = `${state.design}.${ext}`;
    nav.append(el("a", { href: `/api/files/${encodeURIComponent(name)}?${query()}`, download: name, id: "dl-" + ext },
      ext === "md" ? "build sheet" : ext.toUpperCase()));
  }
}

function drawPlot(s) {
  const W = 440, H = 260, L = 48, R = 26, T = 12, B = 36;
  const rows = s.rows;
  const xs = rows.map((r) => r.current_a);
  const x0 = xs[0], x1 = xs[xs.length - 1];
  const ts = rows.map((r) => r.t_osc_s).filter((t) => t !== null);
  let yMax = Math.max(1, ...(s.t_osc_s ? [s.t_osc_s * 3] : ts));
  yMax = Math.min(yMax, Math.max(...ts, 1)) * 1.05;
  const X = (x) => L + (x - x0) / (x1 - x0) * (W - L - R);
  const Y = (y) => H - B - Math.min(y, yMax) / yMax * (H - T - B);
  let path = "", pen = false;
  for (const r of rows) {
    if (r.t_osc_s === null || r.t_osc_s > yMax) { pen = false; continue; }
    path += (pen ? "L" : "M") + X(r.current_a).toFixed(1) + " " + Y(r.t_osc_s).toFixed(1);
    pen = true;
  }
  const ns = "http://www.w3.org/2000/svg";
  const svg = document.createElementNS(ns, "svg");
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  const add = (tag, attrs, text) => {
    const e = document.createElementNS(ns, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    if (text !== undefined) e.textContent = text;
    svg.append(e);
    return e;
  };
  if (s.window_a) {
    const a = Math.max(x0, s.window_a[0]), b = Math.min(x1, s.window_a[1] === null ? x1 : s.window_a[1]);
    if (b > a) add("rect", { x: X(a), y: T, width: X(b) - X(a), height: H - T - B, fill: "#e8f4ea" });
  }
  add("line", { x1: L, y1: H - B, x2: W - R, y2: H - B, stroke: "#444" });
  add("line", { x1: L, y1: T, x2: L, y2: H - B, stroke: "#444" });
  for (let k = 0; k <= 4; k++) {
    const x = x0 + (x1 - x0) * k / 4, y = yMax * k / 4;
    add("text", { x: X(x), y: H - B + 16, "text-anchor": "middle", "font-size": 11 }, x.toFixed(3));
    add("text", { x: L - 6, y: Y(y) + 4, "text-anchor": "end", "font-size": 11 }, y.toFixed(1));
  }
  add("text", { x: (L + W - R) / 2, y: H - 4, "text-anchor": "middle", "font-size": 12 }, "supply current, A");
  add("text", { x: 12, y: (T + H - B) / 2, "font-size": 12, transform: `rotate(-90 12 ${(T + H - B) / 2})`, "text-anchor": "middle" }, "period, s");
  add("path", { d: path, fill: "none", stroke: "#1060c0", "stroke-width": 2 });
  if (s.i_min_a !== null && s.i_min_a >= x0 && s.i_min_a <= x1) {
    add("line", { x1: X(s.i_min_a), y1: T, x2: X(s.i_min_a), y2: H - B, stroke: "#999", "stroke-dasharray": "4 3" });
  }
  if (s.t_osc_s !== null && s.current_a >= x0 && s.current_a <= x1) {
    add("circle", { cx: X(s.current_a), cy: Y(s.t_osc_s), r: 5, fill: "#d03010", id: "operating-point" });
    add("text", { x: X(s.current_a) + 8, y: Y(s.t_osc_s) - 8, "font-size": 12 }, `${s.t_osc_s.toFixed(3)} s at ${s.current_a.toFixed(3)} A`);
  }
  $("plot").replaceChildren(svg);
}

// The folded faces, drawn back to front on a 2-D canvas (painter's
// algorithm) with flat shading: enough for a few dozen faces, no library.
function drawFolded() {
  const cv = $("folded"), g = cv.getContext("2d");
  g.clearRect(0, 0, cv.width, cv.height);
  const faces = state.faces;
  if (!faces.length) return;
  let min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (const f of faces) for (const p of f.points) for (let i = 0; i < 3; i++) { min[i] = Math.min(min[i], p[i]); max[i] = Math.max(max[i], p[i]); }
  const c = min.map((m, i) => (m + max[i]) / 2);
  const size = Math.max(...max.map((m, i) => m - min[i]), 1);
  const cy = Math.cos(state.yaw), sy = Math.sin(state.yaw), cp = Math.cos(state.pitch), sp = Math.sin(state.pitch);
  const view = (p) => {
    const x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    const x1 = cy * x - sy * y, y1 = sy * x + cy * y;
    return [x1, cp * z - sp * y1, sp * z + cp * y1]; // screen x, screen y (up), depth (toward viewer)
  };
  const scale = Math.min(cv.width, cv.height) * 0.8 / size;
  const hue = (s) => { let h = 0; for (const ch of s) h = (h * 31 + ch.charCodeAt(0)) % 360; return h; };
  const drawn = faces.map((f) => {
    const q = f.points.map(view);
    let nx = 0, ny = 0, nz = 0;
    for (let i = 0; i < q.length; i++) {
      const a = q[i], b = q[(i + 1) % q.length];
      nx += (a[1] - b[1]) * (a[2] + b[2]); ny += (a[2] - b[2]) * (a[0] + b[0]); nz += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const n = Math.hypot(nx, ny, nz) || 1;
    const depth = q.reduce((s, p) => s + p[2], 0) / q.length;
    return { q, depth, light: 0.35 + 0.65 * Math.abs(nz / n), part: f.part };
  }).sort((a, b) => a.depth - b.depth);
  for (const d of drawn) {
    g.beginPath();
    d.q.forEach((p, i) => {
      const x = cv.width / 2 + p[0] * scale, y = cv.height / 2 - p[1] * scale;
      if (i) g.lineTo(x, y); else g.moveTo(x, y);
    });
    g.closePath();
    g.fillStyle = `hsl(${hue(d.part)}, 45%, ${Math.round(30 + 45 * d.light)}%)`;
    g.strokeStyle = "#333";
    g.lineWidth = 0.7;
    g.fill(); g.stroke();
  }
}

function dragToRotate() {
  const cv = $("folded");
  let last = null;
  cv.addEventListener("pointerdown", (e) => { last = [e.clientX, e.clientY]; cv.setPointerCapture(e.pointerId); });
  cv.addEventListener("pointermove", (e) => {
    if (!last) return;
    state.yaw += (e.clientX - last[0]) * 0.01;
    state.pitch = Math.max(-1.55, Math.min(1.55, state.pitch + (e.clientY - last[1]) * 0.01));
    last = [e.clientX, e.clientY];
    drawFolded();
  });
  cv.addEventListener("pointerup", () => { last = null; });
}

async function loadSchema() {
  const r = await fetch("/api/schema?template=" + encodeURIComponent(state.template));
  const v = await r.json();
  if (!r.ok) { showError(v); return false; }
  state.schema = v;
  buildForm();
  return true;
}

async function start() {
  const q = new URLSearchParams(location.search);
  const t = await (await fetch("/api/templates")).json();
  const fill = (sel, items) => sel.replaceChildren(...items.map((i) => el("option", { value: i }, i)));
  fill($("template"), t.templates);
  fill($("profile"), t.profiles);
  fill($("dxf_version"), t.dxf_versions);
  state.template = q.get("template") || t.templates[0];
  state.profile = q.get("profile") || "plain";
  state.dxf = q.get("dxf_version") || "r2000";
  for (const s of q.getAll("set")) {
    const i = s.indexOf("=");
    if (i > 0) state.sets.set(s.slice(0, i), s.slice(i + 1));
  }
  $("template").value = state.template;
  $("profile").value = state.profile;
  $("dxf_version").value = state.dxf;
  $("template").addEventListener("change", async () => {
    state.template = $("template").value;
    state.sets.clear();
    if (await loadSchema()) schedule();
  });
  $("profile").addEventListener("change", () => { state.profile = $("profile").value; schedule(); });
  $("dxf_version").addEventListener("change", () => { state.dxf = $("dxf_version").value; schedule(); });
  dragToRotate();
  if (await loadSchema()) update();
}

start();
