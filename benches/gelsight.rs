//! The simulated GelSight Mini: rendering one 320 × 240 RGB frame of a pressed,
//! sheared contact (height map, shading, 63 markers, blur, noise), tracking
//! its markers (luma conversion included), both in a row (the sensor's work
//! per finger and frame), and the marker features of one frame.

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_core::{FingerContact, MarkerSample};
use gentlegrip_gelsight::{FrameTracker, GelRenderer, GelSightModel, tracker_config};
use gentlegrip_marker_tracker::{ContactImage, ContactImageConfig, GreyFrame, MarkerNeighbours};
use nalgebra::Vector2;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let model = GelSightModel::default();
    let mut renderer = GelRenderer::new(&model, 1);
    let mut rgb = vec![0; renderer.frame_bytes()];
    let mut truth = vec![[0.0; 2]; model.markers_per_finger()];
    let mut markers = vec![MarkerSample::default(); model.markers_per_finger()];
    let contact = FingerContact {
        in_contact: true,
        normal_force_n: 2.0,
        contact_radius_m: 3e-3,
        indentation_m: 0.6e-3,
        pad_indentation_m: 0.6e-3,
        shear_displacement_m: Vector2::new(0.02e-3, 0.15e-3),
        load_ratio: 0.6,
        ..FingerContact::default()
    };
    if renderer
        .render(&FingerContact::default(), &mut rgb, &mut truth)
        .is_err()
    {
        return;
    }
    let Ok(mut tracker) = FrameTracker::new(
        model.width_px,
        model.height_px,
        model.pixel_m(),
        tracker_config(&model),
    ) else {
        return;
    };
    if tracker.set_reference(&rgb).is_err() {
        return;
    }
    let reference_grey: Vec<u8> = rgb.chunks_exact(3).map(|p| p[1]).collect();
    let mut group = c.benchmark_group("gelsight");
    group.bench_function("render-320x240", |b| {
        b.iter(|| black_box(renderer.render(black_box(&contact), &mut rgb, &mut truth)))
    });
    group.bench_function("track-320x240", |b| {
        b.iter(|| black_box(tracker.track(black_box(&rgb), &mut markers)))
    });
    group.bench_function("render-and-track-320x240", |b| {
        b.iter(|| {
            let _ = renderer.render(black_box(&contact), &mut rgb, &mut truth);
            black_box(tracker.track(&rgb, &mut markers))
        })
    });
    let rest: Vec<[f64; 2]> = markers
        .iter()
        .map(|m| [m.position_m.x, m.position_m.y])
        .collect();
    let neighbours = MarkerNeighbours::new(&rest, 1.5);
    let grey: Vec<u8> = rgb.chunks_exact(3).map(|p| p[1]).collect();
    let (w, h) = (model.width_px, model.height_px);
    let (Ok(reference), Ok(now)) = (
        GreyFrame::new(w, h, &reference_grey),
        GreyFrame::new(w, h, &grey),
    ) else {
        return;
    };
    group.bench_function("features-63-markers", |b| {
        b.iter(|| {
            let strain = neighbours.local_strain(
                |k| [markers[k].displacement_m.x, markers[k].displacement_m.y],
                |k| markers[k].tracked,
            );
            let picture = ContactImage::measure(&reference, &now, &ContactImageConfig::default());
            black_box((strain, picture))
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
