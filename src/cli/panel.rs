//! `cutfold panel`: copies of designs on stock sheets.

use super::args::{DesignArgs, PanelArgs};
use super::{exit, load, print_json, profile, stock, write, Fail};
use cutfold::export;

/// Places, plans and writes one SVG per stock sheet and panel.json.
pub fn run(args: &PanelArgs) -> Result<u8, Fail> {
    let prof = profile(&args.fab)?;
    let stock_mm = stock(Some(&args.stock))?.unwrap_or((300.0, 300.0));
    if args.copies == 0 || args.copies > 10_000 {
        return Err(Fail::input(format!(
            "--copies: expected 1 to 10000, found {}",
            args.copies
        )));
    }
    if !(args.clearance_mm.is_finite() && (0.0..=100.0).contains(&args.clearance_mm)) {
        return Err(Fail::input(format!(
            "--clearance-mm: expected 0 to 100 mm, found {}",
            args.clearance_mm
        )));
    }
    let templates: Vec<Option<String>> = if args.templates.is_empty() {
        vec![None]
    } else {
        args.templates.iter().cloned().map(Some).collect()
    };
    let total_copies = templates.len() * args.copies;
    if total_copies > cutfold::panel::MAX_COPIES {
        return Err(Fail::input(format!(
            "--copies {} of {} templates: {total_copies} copies, more than the {} a panel may hold",
            args.copies,
            templates.len(),
            cutfold::panel::MAX_COPIES
        )));
    }
    let mut sheets = Vec::new();
    for t in templates {
        let built = load(&DesignArgs {
            template: t,
            sets: args.sets.clone(),
            constants: args.constants.clone(),
        })?;
        sheets.push(built.sheet);
    }
    let panel = cutfold::panel::place(&sheets, args.copies, stock_mm, args.clearance_mm)
        .map_err(Fail::design)?;
    let page = export::Page {
        rect: kurbo::Rect::new(0.0, 0.0, stock_mm.0, stock_mm.1),
    };
    let opts = export::Options {
        profile: prof.clone(),
        ..Default::default()
    };
    let mut total = cutfold::fab::JobStats::default();
    let mut files = Vec::new();
    for (k, st) in panel.stocks.iter().enumerate() {
        let refs: Vec<&cutfold::sheet::Sheet> = st.sheets.iter().collect();
        let plan = cutfold::fab::plan_many(&refs, &prof).map_err(Fail::design)?;
        let title = format!(
            "panel {} of {} - cutfold {}",
            k + 1,
            panel.stocks.len(),
            env!("CARGO_PKG_VERSION")
        );
        let meta = serde_json::json!({"stock": k + 1, "job": plan.stats}).to_string();
        let svg = export::svg::render(&plan, page, &title, &meta, &opts);
        let name = format!("panel-{}.svg", k + 1);
        write(&args.output, &name, svg.as_bytes())?;
        files.push(name);
        total += &plan.stats;
    }
    let report = serde_json::json!({
        "stock_mm": [stock_mm.0, stock_mm.1],
        "stocks": panel.stocks.len(),
        "copies": panel.placements.len(),
        "utilisation": panel.utilisation,
        "clearance_mm": args.clearance_mm,
        "job": total,
        "placements": panel.placements,
        "files": files,
    });
    let text = serde_json::to_string_pretty(&export::json::round(report.clone()))
        .unwrap_or_default()
        + "\n";
    write(&args.output, "panel.json", text.as_bytes())?;
    if args.json {
        print_json(report);
    } else {
        println!(
            "{} copies on {} stock sheet(s) of {} × {} mm, utilisation {:.1} %, cut {:.0} mm, travel {:.0} mm, {} pierces, about {:.0} s",
            panel.placements.len(),
            panel.stocks.len(),
            stock_mm.0,
            stock_mm.1,
            panel.utilisation * 100.0,
            total.cut_length_mm,
            total.travel_length_mm,
            total.pierces,
            total.job_time_s
        );
    }
    Ok(exit::OK)
}
