// Reads FOLD files with the FOLD reference library and Rabbit Ear, the
// tools Origami Simulator users rely on. Exit 1 with a message on any
// problem. Usage: node tests/fold_check.js FILE...
const fs = require("fs");
const ear = require("rabbit-ear");
const FOLD = require("fold");
let bad = 0;
for (const file of process.argv.slice(2)) {
  const g = JSON.parse(fs.readFileSync(file, "utf8"));
  const problems = [];
  for (const key of ["vertices_coords", "edges_vertices", "edges_assignment", "edges_foldAngle", "faces_vertices"]) {
    if (!Array.isArray(g[key])) problems.push(`missing ${key}`);
  }
  const v = ear.graph.validate(g);
  if (v.summary !== "valid") problems.push(`rabbit-ear: ${JSON.stringify(v)}`);
  // Planar already: fragmenting (splitting crossing edges) must not add
  // vertices or edges.
  const copy = JSON.parse(JSON.stringify(g));
  ear.graph.fragment(copy);
  if (copy.vertices_coords.length !== g.vertices_coords.length || copy.edges_vertices.length !== g.edges_vertices.length) {
    problems.push(`edges cross or overlap: fragment went from ${g.vertices_coords.length} vertices / ${g.edges_vertices.length} edges to ${copy.vertices_coords.length} / ${copy.edges_vertices.length}`);
  }
  // The reference library's conversions run on it.
  const vv = FOLD.convert.edges_vertices_to_vertices_vertices_sorted(JSON.parse(JSON.stringify(g)));
  if (!vv.vertices_vertices || vv.vertices_vertices.length !== g.vertices_coords.length) problems.push("fold: vertices_vertices failed");
  const m = FOLD.filter.mountainEdges(g).length, val = FOLD.filter.valleyEdges(g).length;
  g.edges_assignment.forEach((a, i) => {
    const ang = g.edges_foldAngle[i];
    if ((a === "V" && !(ang > 0)) || (a === "M" && !(ang < 0)) || ((a === "B" || a === "F") && ang !== 0)) problems.push(`edge ${i}: ${a} with angle ${ang}`);
  });
  // Faces counter-clockwise (positive shoelace area).
  g.faces_vertices.forEach((f, i) => {
    let area = 0;
    f.forEach((a, k) => { const p = g.vertices_coords[a], q = g.vertices_coords[f[(k + 1) % f.length]]; area += p[0] * q[1] - q[0] * p[1]; });
    if (!(area > 0)) problems.push(`face ${i} is not counter-clockwise`);
  });
  if (problems.length) { bad++; console.log(`${file}: ${problems.join("; ")}`); }
  else console.log(`${file}: ok (${g.vertices_coords.length} vertices, ${g.edges_vertices.length} edges, ${g.faces_vertices.length} faces, ${m} M, ${val} V)`);
}
process.exit(bad ? 1 : 0);
