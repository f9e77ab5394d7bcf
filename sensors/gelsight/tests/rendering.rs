//! The rendered GelSight frames: the tracker finds the true markers on them,
//! the markers show the contact's mechanics, and bad input is a typed error.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{FingerContact, MarkerSample};
use gentlegrip_gelsight::{FrameTracker, GelRenderer, GelSightModel, RenderError, tracker_config};
use gentlegrip_marker_tracker::{MarkerState, TrackError};
use nalgebra::Vector2;

fn contact(radius_mm: f64, depth_mm: f64, shear_mm: [f64; 2], load_ratio: f64) -> FingerContact {
    FingerContact {
        in_contact: true,
        normal_force_n: 2.0,
        contact_radius_m: radius_mm * 1e-3,
        indentation_m: depth_mm * 1e-3,
        pad_indentation_m: depth_mm * 1e-3,
        shear_displacement_m: Vector2::new(shear_mm[0], shear_mm[1]) * 1e-3,
        load_ratio,
        ..FingerContact::default()
    }
}

struct Rig {
    model: GelSightModel,
    renderer: GelRenderer,
    tracker: FrameTracker,
    rgb: Vec<u8>,
    truth: Vec<[f64; 2]>,
    markers: Vec<MarkerSample>,
}

impl Rig {
    fn new(seed: u64) -> Rig {
        let model = GelSightModel::default();
        let mut renderer = GelRenderer::new(&model, seed);
        let mut rgb = vec![0; renderer.frame_bytes()];
        let mut truth = vec![[0.0; 2]; model.markers_per_finger()];
        renderer
            .render(&FingerContact::default(), &mut rgb, &mut truth)
            .unwrap();
        let mut tracker = FrameTracker::new(
            model.width_px,
            model.height_px,
            model.pixel_m(),
            tracker_config(&model),
        )
        .unwrap();
        assert_eq!(tracker.set_reference(&rgb).unwrap(), 63);
        let markers = vec![MarkerSample::default(); 63];
        Rig {
            model,
            renderer,
            tracker,
            rgb,
            truth,
            markers,
        }
    }

    /// Render and track `c`, reached in `steps` frames from the last state.
    fn show(&mut self, from: &FingerContact, to: &FingerContact, steps: usize) {
        for k in 1..=steps {
            let f = k as f64 / steps as f64;
            let mix = |a: f64, b: f64| a + f * (b - a);
            let c = FingerContact {
                in_contact: to.in_contact,
                contact_radius_m: mix(from.contact_radius_m, to.contact_radius_m),
                indentation_m: mix(from.indentation_m, to.indentation_m),
                pad_indentation_m: mix(from.pad_indentation_m, to.pad_indentation_m),
                shear_displacement_m: from.shear_displacement_m
                    + f * (to.shear_displacement_m - from.shear_displacement_m),
                location_m: from.location_m + f * (to.location_m - from.location_m),
                load_ratio: mix(from.load_ratio, to.load_ratio),
                ..*to
            };
            self.renderer
                .render(&c, &mut self.rgb, &mut self.truth)
                .unwrap();
            self.tracker.track(&self.rgb, &mut self.markers).unwrap();
        }
    }

    /// RMS distance of the tracked markers from the true ones, pixels, and how many were tracked.
    fn error_px(&self) -> (f64, usize) {
        let field = self.tracker.tracker().field();
        let (mut sq, mut n) = (0.0, 0);
        for k in 0..63 {
            if field.states()[k] == MarkerState::Tracked {
                let (p, t) = (field.positions()[k], self.truth[k]);
                sq += (p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2);
                n += 1;
            }
        }
        ((sq / n.max(1) as f64).sqrt(), n)
    }
}

#[test]
fn the_tracker_finds_the_true_markers_within_a_fifth_of_a_pixel() {
    let none = FingerContact::default();
    let pressed = contact(3.0, 0.6, [0.0, 0.0], 0.0);
    let sheared = contact(3.0, 0.6, [0.05, 0.15], 0.6);
    let sliding = contact(3.0, 0.6, [0.0, 0.25], 1.0);
    let off_centre = FingerContact {
        location_m: Vector2::new(-3e-3, 2e-3),
        ..contact(4.0, 0.8, [0.1, -0.1], 0.4)
    };
    let (mut worst, mut sum_sq, mut count) = (0.0f64, 0.0, 0usize);
    for seed in 1..=3 {
        let mut rig = Rig::new(seed);
        for (from, to) in [
            (&none, &pressed),
            (&pressed, &sheared),
            (&sheared, &sliding),
            (&sliding, &off_centre),
        ] {
            rig.show(from, to, 8);
            let (rms, n) = rig.error_px();
            assert_eq!(n, 63, "seed {seed}: every marker tracked");
            worst = worst.max(rms);
            sum_sq += rms * rms * n as f64;
            count += n;
        }
    }
    let overall = (sum_sq / count as f64).sqrt();
    println!(
        "tracked vs true markers: {overall:.3} px RMS over {count} positions, worst frame {worst:.3} px"
    );
    assert!(overall <= 0.2, "{overall} px RMS");
}

#[test]
fn markers_hidden_by_a_covered_patch_are_flagged_lost_and_the_others_kept() {
    let mut rig = Rig::new(5);
    rig.show(
        &FingerContact::default(),
        &contact(3.0, 0.5, [0.0, 0.1], 0.5),
        4,
    );
    // Cover the left third of the frame with flat grey.
    let w = rig.model.width_px;
    for y in 0..rig.model.height_px {
        for x in 0..w / 3 {
            rig.rgb[3 * (y * w + x)..3 * (y * w + x) + 3].fill(150);
        }
    }
    rig.tracker.track(&rig.rgb, &mut rig.markers).unwrap();
    let field = rig.tracker.tracker().field();
    for k in 0..63 {
        let left = field.reference()[k][0] < (w / 3) as f64 - 5.0;
        assert_eq!(!rig.markers[k].tracked, left, "marker {k}");
        assert_eq!(field.states()[k] == MarkerState::Lost, left, "marker {k}");
    }
    // A blank frame loses them all: flagged, not an error.
    rig.rgb.fill(0);
    let summary = rig.tracker.track(&rig.rgb, &mut rig.markers).unwrap();
    assert_eq!((summary.tracked, summary.lost), (0, 63));
    assert!(rig.markers.iter().all(|m| !m.tracked));
}

#[test]
fn the_markers_show_spreading_a_rigid_stick_zone_and_a_lagging_annulus() {
    let model = GelSightModel::default();
    let renderer = GelRenderer::new(&model, 1);
    let rest = renderer.rest_markers_px().to_vec();
    let pix = model.pixel_m();
    let centre = [
        0.5 * (model.width_px as f64 - 1.0),
        0.5 * (model.height_px as f64 - 1.0),
    ];
    let mut moved = vec![[0.0; 2]; 63];
    let disp = |moved: &[[f64; 2]], k: usize| {
        Vector2::new(moved[k][0] - rest[k][0], moved[k][1] - rest[k][1]) * pix
    };
    let from_centre = |k: usize| Vector2::new(rest[k][0] - centre[0], rest[k][1] - centre[1]) * pix;
    // The middle marker (row 3, column 4) sits at the frame's centre.
    assert!(from_centre(31).norm() < 1e-9);

    // A press alone: the centre stays, every other marker moves outward.
    let press = contact(4.0, 0.8, [0.0, 0.0], 0.0);
    renderer.true_markers_px(&press, &mut moved).unwrap();
    assert!(disp(&moved, 31).norm() < 1e-12);
    for k in (0..63).filter(|&k| k != 31) {
        let (d, r) = (disp(&moved, k), from_centre(k));
        assert!(
            d.dot(&r) > 0.0 && d.perp(&r).abs() < 1e-9 * d.norm().max(1e-12),
            "marker {k}"
        );
    }

    // A shear at Q/T = 0.6 along the lift (+y on the pad, up the image):
    // stick radius a(0.4)^{1/3} = 2.95 mm. Markers within it move by the full
    // shear, markers in the annulus and outside by less, farther ones less still.
    let shear = contact(4.0, 0.0001, [0.0, 0.2], 0.6);
    renderer.true_markers_px(&shear, &mut moved).unwrap();
    let stick_m = 4e-3 * 0.4f64.cbrt();
    let along = |k: usize| -disp(&moved, k).y / 0.2e-3; // image y is down
    let mut by_distance: Vec<(f64, f64)> =
        (0..63).map(|k| (from_centre(k).norm(), along(k))).collect();
    by_distance.sort_by(|a, b| a.0.total_cmp(&b.0));
    for &(r, u) in &by_distance {
        if r < stick_m {
            assert!((u - 1.0).abs() < 0.01, "stick zone at {r}: {u}");
        } else {
            assert!(u < 1.0 && u > 0.0, "outside the stick zone at {r}: {u}");
        }
    }
    let (near, far) = (by_distance[1], by_distance[62]);
    assert!(far.1 < near.1, "{near:?} {far:?}");
}

#[test]
fn bad_input_is_a_typed_error_not_a_panic() {
    let model = GelSightModel::default();
    let mut renderer = GelRenderer::new(&model, 1);
    let mut rgb = vec![0; renderer.frame_bytes()];
    let mut markers = vec![[0.0; 2]; 63];
    let ok = contact(3.0, 0.5, [0.0, 0.0], 0.0);
    assert!(matches!(
        renderer.render(&ok, &mut rgb[1..], &mut markers),
        Err(RenderError::WrongSize { what: "image", .. })
    ));
    assert!(matches!(
        renderer.render(&ok, &mut rgb, &mut markers[1..]),
        Err(RenderError::WrongSize { what: "marker", .. })
    ));
    for bad in [
        FingerContact {
            indentation_m: f64::NAN,
            pad_indentation_m: f64::NAN,
            ..ok
        },
        FingerContact {
            contact_radius_m: -1e-3,
            ..ok
        },
        FingerContact {
            shear_displacement_m: Vector2::new(f64::INFINITY, 0.0),
            ..ok
        },
    ] {
        assert!(matches!(
            renderer.render(&bad, &mut rgb, &mut markers),
            Err(RenderError::InvalidContact { .. })
        ));
    }
    let mut tracker = FrameTracker::new(
        model.width_px,
        model.height_px,
        model.pixel_m(),
        tracker_config(&model),
    )
    .unwrap();
    let mut out = vec![MarkerSample::default(); 63];
    // Before a reference, and with frames of the wrong size.
    assert!(matches!(
        tracker.track(&rgb, &mut out),
        Err(TrackError::NoReference)
    ));
    assert!(matches!(
        tracker.set_reference(&rgb[3..]),
        Err(TrackError::WrongSize { .. })
    ));
    // A blank reference has no marker to follow.
    rgb.fill(0);
    assert!(matches!(
        tracker.set_reference(&rgb),
        Err(TrackError::NoMarkersInReference)
    ));
}

#[test]
fn an_untouched_frame_is_the_flat_level_under_vignetting_and_the_contact_mask_its_disc() {
    let model = GelSightModel {
        noise_std: 0.0,
        blur_sigma_px: 0.0,
        ..GelSightModel::default()
    };
    let mut renderer = GelRenderer::new(&model, 1);
    let mut rgb = vec![0; renderer.frame_bytes()];
    let mut markers = vec![[0.0; 2]; 63];
    renderer
        .render(&FingerContact::default(), &mut rgb, &mut markers)
        .unwrap();
    // At the centre column between two markers' rows the gel is flat and lit at the flat level.
    let (w, h) = (model.width_px, model.height_px);
    let y = (markers[31][1] + markers[40][1]) as usize / 2;
    let centre = 3 * (y * w + w / 2);
    for c in 0..3 {
        assert!(
            (f64::from(rgb[centre + c]) - model.flat_level).abs() <= 1.5,
            "{}",
            rgb[centre + c]
        );
    }
    // The corners are darker by the vignetting.
    assert!(f64::from(rgb[0]) < model.flat_level * (1.0 - 0.9 * model.vignetting));
    let c = contact(3.0, 0.5, [0.0, 0.0], 0.0);
    let mut mask = vec![false; w * h];
    renderer.contact_mask(&c, &mut mask).unwrap();
    let area_px = mask.iter().filter(|&&m| m).count() as f64;
    let disc_px = std::f64::consts::PI * (3e-3 / model.pixel_m()).powi(2);
    assert!(
        (area_px / disc_px - 1.0).abs() < 0.02,
        "{area_px} vs {disc_px}"
    );
    // Pressed, the contact changes the colour of the disc's rim, not of the far gel.
    renderer.render(&c, &mut rgb, &mut markers).unwrap();
    let rim = 3 * ((h / 2) * w + w / 2 + (2.5e-3 / model.pixel_m()) as usize);
    assert!(
        rgb[rim..rim + 3]
            .iter()
            .any(|&a| (f64::from(a) - model.flat_level).abs() > 10.0),
        "{:?}",
        &rgb[rim..rim + 3]
    );
}
