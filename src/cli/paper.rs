//! `hitch paper`: the eight examples of the seed paper (§5) with hitch's
//! results — the paper's algorithm in the paper's and the corrected chart,
//! then exact steering — as a table (stdout, Markdown, JSON) and one SVG
//! per figure.

use std::path::PathBuf;

use anyhow::Context;
// The paper's eight examples and the runner of the table (shared with
// hitch-planner's tests, which check the same rows, and hitch-probe).
mod paper_examples;
mod paper_table;

use paper_table::{markdown, run_all};

/// Arguments of `hitch paper`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// Output directory for `paper.md`, `paper.json` and the SVGs.
    #[arg(long, default_value = "paper-out")]
    pub(crate) out: PathBuf,
    /// Also write each figure as a PNG beside its SVG (rendered by resvg).
    #[arg(long)]
    pub(crate) png: bool,
}

/// Run `hitch paper`.
pub(crate) fn run(a: Args) -> anyhow::Result<()> {
    let t0 = std::time::Instant::now();
    // The output folder is made and tried before the run, so an
    // unwritable place fails at once, not after the whole table.
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let probe = a.out.join(".hitch-write-test");
    std::fs::write(&probe, b"").with_context(|| format!("writing into {}", a.out.display()))?;
    let _ = std::fs::remove_file(&probe);
    let rows = run_all()?;
    let md = markdown(&rows);
    print!("{md}");
    let mut doc = String::from("# hitch paper: the seed paper's eight examples\n\n");
    doc.push_str(&md);
    doc.push_str(
        "\nε: max-norm over (x, y, θ, φ), angles mod 2π. First columns: the paper's algorithm for the figure \
         (one nilpotent step; improved = restarts along the curve for parking 2–5; best phase of the \
         figure-eight family for reparking), first step in parentheses. Exact: Levenberg–Marquardt on the \
         true system from nilpotent starts.\n",
    );
    std::fs::write(a.out.join("paper.md"), doc)?;
    std::fs::write(
        a.out.join("paper.json"),
        serde_json::to_string_pretty(&crate::cli::output::envelope(
            "paper",
            serde_json::json!({ "rows": rows }),
        ))?,
    )?;
    for r in &rows {
        let name = r.example.figure.replace(' ', "");
        let e = &r.example;
        let t = format!(
            "{}: (l_r, l_t) = ({}, {}), exact steering, error {:.1e}, cost {:.3}",
            e.figure, e.lengths.0, e.lengths.1, r.eps_exact, r.cost_exact
        );
        let figure = |file: String, svg: String| {
            let png = a.png.then(|| a.out.join(format!("{file}.png")));
            crate::cli::figure::write(
                &svg,
                Some(&a.out.join(format!("{file}.svg"))),
                png.as_deref(),
            )
        };
        figure(name.clone(), r.plan.svg(Some(t))?)?;
        let t = format!(
            "{}: the paper's algorithm (paper's chart), error {:.1e}",
            e.figure, r.eps_paper
        );
        figure(format!("{name}-paper"), r.paper_plan.svg(Some(t))?)?;
    }
    eprintln!(
        "wrote {}/paper.md, paper.json and {} SVGs{} in {:.1} s",
        a.out.display(),
        2 * rows.len(),
        if a.png { " and PNGs" } else { "" },
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
