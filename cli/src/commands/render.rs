//! `gentlegrip render gelsight`: what a GelSight Mini on one finger sees during
//! a simulated grasp, as PNG frames.

use anyhow::{Context, Result, bail};
use gentlegrip_core::Time;
use gentlegrip_experiments::gelsight_frames::{self, GelSightMoment, GelSightRequest};
use gentlegrip_experiments::outputs;
use gentlegrip_gelsight::GelSightModel;
use gentlegrip_gelsight::camera::write_png;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A time as written on the command line: `2.5s`, `2500ms` or `2.5` (seconds).
pub fn parse_time(text: &str) -> Result<Time> {
    let t = text.trim();
    let (number, scale) = if let Some(ms) = t.strip_suffix("ms") {
        (ms, 1e-3)
    } else if let Some(s) = t.strip_suffix('s') {
        (s, 1.0)
    } else {
        (t, 1.0)
    };
    let value: f64 = number
        .trim()
        .parse()
        .with_context(|| format!("`{text}` is not a time (write 2.5s, 2500ms or 2.5)"))?;
    let seconds = value * scale;
    if !(seconds.is_finite() && seconds >= 0.0) {
        bail!("`{text}` is not a time of zero or more seconds");
    }
    Ok(Time::from_secs_f64(seconds))
}

/// The sensor parameters: the defaults, or a TOML file of [`GelSightModel`] keys.
pub fn model(file: Option<&Path>) -> Result<GelSightModel> {
    let Some(path) = file else {
        return Ok(GelSightModel::default());
    };
    let text = gentlegrip_core::read_capped::read_text(
        path,
        gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
    )
    .with_context(|| format!("reading {}", path.display()))?;
    let m: GelSightModel = toml::from_str(&text)
        .with_context(|| format!("{}: not GelSight parameters", path.display()))?;
    m.check_ranges()
        .with_context(|| format!("{}", path.display()))?;
    Ok(m)
}

/// What to write.
pub enum Output {
    /// One PNG: a frame, or the frames side by side.
    Image(PathBuf),
    /// A folder of frames, one per sensor frame of the whole scenario.
    Video(PathBuf),
}

/// Render, write, and return the report to print.
pub fn render(
    pipeline: &str,
    object: &gentlegrip_sim::ObjectSpec,
    scenario: &gentlegrip_sim::Scenario,
    mut request: GelSightRequest,
    output: &Output,
    arrows: Option<f64>,
    progress: &gentlegrip_experiments::ProgressFn<'_>,
) -> Result<String> {
    let (config, label) = super::inputs::pipeline(pipeline)?;
    if let Output::Video(_) = output {
        request.times = gelsight_frames::frame_times(&request.model, scenario.duration());
    }
    if request.times.is_empty() {
        bail!("name at least one instant with --at (or ask for --video)");
    }
    match output {
        Output::Image(path) => outputs::ready_file(path)?,
        Output::Video(dir) => outputs::ready_dir(dir)?,
    }
    if let Some(g) = arrows
        && !(g.is_finite() && g > 0.0)
    {
        bail!("--arrows {g} is not a positive gain");
    }
    let mut moments = gelsight_frames::render(&config, object, scenario, &request, progress)
        .with_context(|| format!("rendering {label} on `{}`", object.name))?;
    if let Some(gain) = arrows {
        for x in &mut moments {
            let (rest, now) = (x.rest_markers_px.clone(), x.true_markers_px.clone());
            gelsight_frames::draw_displacements(
                &mut x.rgb,
                request.model.width_px,
                &rest,
                &now,
                gain,
                [255, 40, 40],
            );
        }
    }
    let m = &request.model;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "GelSight Mini on finger {} of `{}`, object `{}`, scenario `{}`, seed {}",
        request.finger, config.name, object.name, scenario.name, request.seed
    );
    let _ = writeln!(
        s,
        "  {:>7}  {:>8}  {:>8}  {:>8}  {:>7}  {:>10}  {:>9}  {:>10}  {:>11}",
        "t [s]",
        "F_N [N]",
        "a [mm]",
        "d [mm]",
        "Q/T",
        "slip [mm/s]",
        "tracked",
        "RMS [px]",
        "shift [px]"
    );
    for moment in &moments {
        let _ = writeln!(s, "{}", row(moment, m.markers_per_finger()));
    }
    match output {
        Output::Image(path) => {
            let frames: Vec<&[u8]> = moments.iter().map(|x| x.rgb.as_slice()).collect();
            let (w, rgb) = gelsight_frames::strip(&frames, m.width_px, m.height_px, 4);
            write_png(path, w, m.height_px, &rgb)?;
            let _ = writeln!(
                s,
                "  frame{}       {}",
                if moments.len() > 1 { "s" } else { "" },
                path.display()
            );
        }
        Output::Video(dir) => {
            let mut csv = String::from(
                "frame,t_s,normal_force_n,contact_radius_m,indentation_m,load_ratio,slip_velocity_m_per_s,tracked,tracking_rms_px\n",
            );
            for (k, moment) in moments.iter().enumerate() {
                write_png(
                    &dir.join(format!("frame-{k:05}.png")),
                    m.width_px,
                    m.height_px,
                    &moment.rgb,
                )?;
                let c = &moment.contact;
                let _ = writeln!(
                    csv,
                    "{k},{},{},{},{},{},{},{},{}",
                    moment.time.as_secs_f64(),
                    c.normal_force_n,
                    c.contact_radius_m,
                    c.indentation_m,
                    c.load_ratio,
                    c.slip_velocity_m_per_s.norm(),
                    moment.tracked,
                    moment.tracking_rms_px
                );
            }
            let csv_path = dir.join("frames.csv");
            std::fs::write(&csv_path, csv)
                .with_context(|| format!("writing {}", csv_path.display()))?;
            let _ = writeln!(
                s,
                "  {} frames      {}/frame-*.png, {}",
                moments.len(),
                dir.display(),
                csv_path.display()
            );
        }
    }
    Ok(s)
}

fn row(moment: &GelSightMoment, markers: usize) -> String {
    let c = &moment.contact;
    format!(
        "  {:>7.3}  {:>8.3}  {:>8.3}  {:>8.3}  {:>7.3}  {:>10.2}  {:>4}/{:<4}  {:>10.3}  {:>11.2}",
        moment.time.as_secs_f64(),
        c.normal_force_n,
        c.contact_radius_m * 1e3,
        c.indentation_m * 1e3,
        c.load_ratio,
        c.slip_velocity_m_per_s.norm() * 1e3,
        moment.tracked,
        markers,
        moment.tracking_rms_px,
        moment.max_displacement_px
    )
}
