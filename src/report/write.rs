//! The report's files: `speed-vs-error.csv` (every row), `speed-vs-error.md` (the table per
//! configuration, Pareto front marked) and `speed-vs-error.svg` (error against time).

use super::{Options, Row};
use kappa::Error;
use kappa::lighting_math::Specular;
use kappa::material::ShadingMode;
use kappa::scene::ShadingChoice;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// One configuration over every scene.
#[derive(Clone, Debug)]
pub struct Summary {
    pub path: &'static str,
    pub shading: ShadingChoice,
    pub specular: Specular,
    /// Milliseconds per frame, summed over the scenes.
    pub ms: f64,
    /// FLIP, mean over the scenes.
    pub flip: f64,
    /// Mean error in 1/255, mean over the scenes.
    pub mean: f64,
    /// 99.9th percentile error in 1/255, largest over the scenes.
    pub p999: f64,
    /// Largest error in 1/255.
    pub max: f64,
    /// PSNR, mean over the scenes (finite ones).
    pub psnr: f64,
    /// On the Pareto front of (time, FLIP): no other configuration is both faster and closer.
    pub pareto: bool,
}

/// `flat`, `gouraud`, `phong` or `auto`.
pub fn shading_name(s: ShadingChoice) -> &'static str {
    match s {
        ShadingChoice::Fixed(ShadingMode::Flat) => "flat",
        ShadingChoice::Fixed(ShadingMode::Gouraud) => "gouraud",
        ShadingChoice::Fixed(ShadingMode::Phong) => "phong",
        ShadingChoice::Auto { .. } => "auto",
    }
}

fn label(path: &str, shading: ShadingChoice, specular: Specular) -> String {
    format!("{path} {} {}", shading_name(shading), format!("{specular:?}").to_lowercase())
}

/// The rows grouped per configuration, the Pareto front marked.
pub fn summarise(rows: &[Row]) -> Vec<Summary> {
    let mut groups: BTreeMap<String, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        groups.entry(label(r.path, r.shading, r.specular)).or_default().push(r);
    }
    let mut out: Vec<Summary> = groups
        .values()
        .map(|g| {
            let n = g.len() as f64;
            let finite: Vec<f64> = g.iter().map(|r| r.errors.psnr).filter(|p| p.is_finite()).collect();
            Summary {
                path: g[0].path,
                shading: g[0].shading,
                specular: g[0].specular,
                ms: g.iter().map(|r| r.ms).sum(),
                flip: g.iter().map(|r| r.errors.flip).sum::<f64>() / n,
                mean: g.iter().map(|r| r.errors.mean).sum::<f64>() / n,
                p999: g.iter().map(|r| r.errors.p999).fold(0.0, f64::max),
                max: g.iter().map(|r| r.errors.max).fold(0.0, f64::max),
                psnr: if finite.is_empty() { f64::INFINITY } else { finite.iter().sum::<f64>() / finite.len() as f64 },
                pareto: false,
            }
        })
        .collect();
    let points: Vec<(f64, f64)> = out.iter().map(|s| (s.ms, s.flip)).collect();
    for (i, s) in out.iter_mut().enumerate() {
        let (t, e) = points[i];
        s.pareto = !points.iter().enumerate().any(|(j, &(t2, e2))| j != i && t2 <= t && e2 <= e && (t2 < t || e2 < e));
    }
    out.sort_by(|a, b| a.ms.total_cmp(&b.ms));
    out
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |e| Error::Write { path: path.to_path_buf(), reason: e.to_string() }
}

/// Writes the three files into `out`.
pub fn all(out: &Path, rows: &[Row], opts: &Options) -> Result<(), Error> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let summary = summarise(rows);
    let csv = out.join("speed-vs-error.csv");
    std::fs::write(&csv, csv_text(rows)).map_err(io(&csv))?;
    let md = out.join("speed-vs-error.md");
    std::fs::write(&md, markdown(&summary, rows, opts)).map_err(io(&md))?;
    let svg = out.join("speed-vs-error.svg");
    plot(&svg, &summary).map_err(|e| Error::Write { path: svg.clone(), reason: e })?;
    Ok(())
}

fn csv_text(rows: &[Row]) -> String {
    let mut s = String::from("scene,path,shading,specular,ms_per_frame,max_255,mean_255,p999_255,psnr_db,flip_mean\n");
    for r in rows {
        let e = &r.errors;
        let _ = writeln!(
            s,
            "{},{},{},{},{:.3},{},{:.4},{},{:.2},{:.5}",
            r.scene,
            r.path,
            shading_name(r.shading),
            format!("{:?}", r.specular).to_lowercase(),
            r.ms,
            e.max,
            e.mean,
            e.p999,
            e.psnr,
            e.flip
        );
    }
    s
}

fn markdown(summary: &[Summary], rows: &[Row], opts: &Options) -> String {
    let scenes: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    let mut s = String::new();
    let _ = writeln!(s, "# Speed against error\n");
    let _ = writeln!(
        s,
        "`kappa report speed-vs-error --frames {} --width {} --height {}`: {} scenes ({}) at {}×{}, \
         each configuration timed as `kappa bench` times it (median ms per frame, summed over the scenes) \
         and compared with a per-pixel f64 reference at 4×4 samples per pixel. Errors are in 8-bit sRGB \
         (1/255); FLIP is the mean over the image, averaged over the scenes. ★ marks the Pareto front \
         (no configuration is both faster and closer). Every row is in `speed-vs-error.csv`.\n",
        opts.frames,
        opts.size.0,
        opts.size.1,
        scenes.len(),
        scenes.iter().copied().collect::<Vec<_>>().join(", "),
        opts.size.0,
        opts.size.1
    );
    let _ = writeln!(s, "![error against time](speed-vs-error.svg)\n");
    let _ = writeln!(s, "| configuration | ms (sum) | FLIP | mean /255 | p99.9 /255 | max /255 | PSNR dB | |");
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---|");
    for x in summary {
        let _ = writeln!(
            s,
            "| {} | {:.1} | {:.4} | {:.3} | {} | {} | {:.1} | {} |",
            label(x.path, x.shading, x.specular),
            x.ms,
            x.flip,
            x.mean,
            x.p999,
            x.max,
            x.psnr,
            if x.pareto { "★" } else { "" }
        );
    }
    auto_against_fixed(&mut s, rows);
    tessellation(&mut s, rows);
    s
}

/// Per scene (CPU f32, Phong specular): auto against each fixed mode. Auto is *wrong* where a
/// faster fixed mode came as close to the reference (FLIP no higher: auto paid for nothing), or
/// where it lost more than 1/255 of mean error against Phong shading (it saved too much).
fn auto_against_fixed(s: &mut String, rows: &[Row]) {
    let of = |scene: &str, shading: ShadingChoice| {
        rows.iter()
            .find(|r| r.scene == scene && r.path == "cpu-f32" && r.specular == Specular::Phong && r.shading == shading)
    };
    let scenes: std::collections::BTreeSet<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    let _ = writeln!(s, "\n## auto against the fixed modes\n");
    let _ = writeln!(
        s,
        "CPU f32, Phong specular. Time and FLIP of `auto` (bound 1/255) beside each fixed mode; *wrong* marks a \
         faster fixed mode as close to the reference as auto (auto paid for nothing), or auto more than 1/255 \
         of mean error behind Phong shading (it saved too much).\n"
    );
    let _ = writeln!(
        s,
        "| scene | auto ms | auto FLIP | flat ms / FLIP | gouraud ms / FLIP | phong ms / FLIP | auto saved vs phong | verdict |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---|");
    for scene in scenes {
        let fixed = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong].map(|m| of(scene, m.into()));
        let (Some(auto), [Some(flat), Some(gouraud), Some(phong)]) = (of(scene, ShadingChoice::AUTO), fixed) else {
            continue;
        };
        let cheaper_as_good =
            [flat, gouraud, phong].iter().any(|f| f.ms < auto.ms * 0.9 && f.errors.flip <= auto.errors.flip);
        let lost = auto.errors.mean - phong.errors.mean > 1.0;
        let verdict = if cheaper_as_good {
            "wrong: a faster mode was as close"
        } else if lost {
            "wrong: too far from phong"
        } else {
            "ok"
        };
        let _ = writeln!(
            s,
            "| {scene} | {:.2} | {:.4} | {:.2} / {:.4} | {:.2} / {:.4} | {:.2} / {:.4} | {:+.0} % | {verdict} |",
            auto.ms,
            auto.errors.flip,
            flat.ms,
            flat.errors.flip,
            gouraud.ms,
            gouraud.errors.flip,
            phong.ms,
            phong.errors.flip,
            (1.0 - auto.ms / phong.ms) * 100.0
        );
    }
}

/// The sphere at three tessellation levels against the finest level's reference (each path,
/// Phong specular): the error of coarse meshes, and of interpolating across them.
fn tessellation(s: &mut String, rows: &[Row]) {
    let family: Vec<&Row> =
        rows.iter().filter(|r| r.scene.starts_with("sphere-") && r.specular == Specular::Phong).collect();
    if family.is_empty() {
        return;
    }
    let _ = writeln!(s, "\n## Tessellation\n");
    let _ = writeln!(
        s,
        "One shiny sphere (σ = 80, a point and a directional light) as a UV sphere of 16, 48 and 256 \
         segments, each against the reference of the 256-segment sphere (Phong specular).\n"
    );
    let _ = writeln!(s, "| scene | path | shading | ms | FLIP | mean /255 | p99.9 /255 | max /255 |");
    let _ = writeln!(s, "|---|---|---|---:|---:|---:|---:|---:|");
    for r in family {
        let e = &r.errors;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.4} | {:.3} | {} | {} |",
            r.scene,
            r.path,
            shading_name(r.shading),
            r.ms,
            e.flip,
            e.mean,
            e.p999,
            e.max
        );
    }
}

fn plot(path: &Path, summary: &[Summary]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let (t0, t1) = summary.iter().fold((f64::MAX, 0.0f64), |(a, b), s| (a.min(s.ms), b.max(s.ms)));
    let (e0, e1) = summary.iter().fold((f64::MAX, 0.0f64), |(a, b), s| (a.min(s.flip), b.max(s.flip)));
    let mut chart = ChartBuilder::on(&root)
        .caption("kappa: error (FLIP, mean) against time (ms per frame, sum over scenes)", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((t0 * 0.8..t1 * 1.25).log_scale(), (e0.max(1e-5) * 0.8..e1 * 1.25).log_scale())
        .map_err(|e| err(&e))?;
    chart.configure_mesh().x_desc("ms per frame (log)").y_desc("FLIP (log)").draw().map_err(|e| err(&e))?;
    let front: Vec<(f64, f64)> = summary.iter().filter(|s| s.pareto).map(|s| (s.ms, s.flip.max(1e-5))).collect();
    chart.draw_series(LineSeries::new(front.clone(), RED.stroke_width(2))).map_err(|e| err(&e))?;
    let colour = |p: &str| match p {
        "cpu-f32" => BLUE,
        "cpu-f64" => BLACK,
        _ => GREEN,
    };
    for s in summary {
        let at = (s.ms, s.flip.max(1e-5));
        let c = colour(s.path);
        chart
            .draw_series(std::iter::once(Circle::new(at, if s.pareto { 6 } else { 4 }, c.filled())))
            .map_err(|e| err(&e))?;
        let name = label(s.path, s.shading, s.specular);
        chart
            .draw_series(std::iter::once(Text::new(name, at, ("sans-serif", 11).into_font().color(&c))))
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
