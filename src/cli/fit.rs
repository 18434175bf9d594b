//! `cutfold fit`: C_th and λ from measured (current, period) pairs.

use super::args::FitArgs;
use super::{exit, load, print_json, write, Fail};
use cutfold::model::fit;

/// Fits, writes the constants fragment and the plot, prints the fit.
pub fn run(args: &FitArgs) -> Result<u8, Fail> {
    // Read like a template: bounded in size, invalid UTF-8 located.
    let data = cutfold::input::Source::from_file(&args.data)
        .map_err(|e| Fail::input(format!("{e} (the measured data)")))?;
    let points = fit::read_csv(&args.data, &data.text).map_err(Fail::input)?;
    let built = load(&args.design)?;
    let f =
        fit::fit(&built.inputs, &points).map_err(|e| Fail::input(format!("{}: {e}", args.data)))?;
    let stem = std::path::Path::new(&args.data)
        .file_stem()
        .map_or("data".to_string(), |s| s.to_string_lossy().to_string());
    write(
        &args.output,
        &format!("{stem}.constants.toml"),
        fit::fragment(&f).as_bytes(),
    )?;
    write(
        &args.output,
        &format!("{stem}.fit.svg"),
        cutfold::plot::fit_svg(&points, &|i| fit::curve(&built.inputs, &f, i)).as_bytes(),
    )?;
    if args.json {
        print_json(serde_json::to_value(&f).unwrap_or_default());
    } else {
        println!("{}", fit::summary(&f));
    }
    Ok(exit::OK)
}
