//! The `sim_gelsight` sensor in a feed, and frames through PNG files.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{
    ErrorKind, FingerContact, ReadStatus, TactileFrame, TactileSensor, Time, attach_feed,
};
use gentlegrip_gelsight::camera::{CameraError, GelSightCamera, PngFolder, write_png};
use gentlegrip_gelsight::{GelRenderer, GelSightModel, MarkerSource, SimGelSight};
use nalgebra::Vector2;

fn pressed(ms: u64) -> FingerContact {
    let f = (ms as f64 / 1000.0).min(1.0);
    FingerContact {
        in_contact: true,
        normal_force_n: 2.0 * f,
        contact_radius_m: 3e-3 * f.sqrt(),
        indentation_m: 0.6e-3 * f,
        pad_indentation_m: 0.6e-3 * f,
        shear_displacement_m: Vector2::new(0.0, 0.1e-3 * f),
        load_ratio: 0.5 * f,
        ..FingerContact::default()
    }
}

#[test]
fn the_sensor_reads_25_frames_a_second_sized_from_its_spec_with_tracked_markers() {
    for source in [MarkerSource::Tracked, MarkerSource::True] {
        let model = GelSightModel {
            markers: source,
            ..GelSightModel::default()
        };
        let mut sensor = SimGelSight::new(model.clone());
        let spec = sensor.spec();
        assert_eq!(spec.markers_per_finger, 63);
        assert_eq!(spec.image.unwrap().bytes(), 320 * 240 * 3);
        let mut feed = attach_feed(&mut sensor, 2, 9).unwrap();
        let mut frame = TactileFrame::for_spec(&spec);
        let mut fresh = 0;
        for ms in 0..=1200 {
            let t = Time::from_millis(ms);
            feed.publish_with(t, |s| {
                s.stamp = t;
                s.fingers.iter_mut().for_each(|c| *c = pressed(ms));
            });
            if sensor.read(t, &mut frame).unwrap() == ReadStatus::Fresh {
                fresh += 1;
            }
        }
        assert_eq!(fresh, 31, "{source:?}: 0, 40, …, 1200 ms");
        for finger in 0..2 {
            let markers = frame.markers_of(finger);
            assert!(markers.iter().all(|m| m.tracked), "{source:?}");
            // Pressed and sheared up the pad: markers near the centre moved up.
            let centre = markers
                .iter()
                .min_by(|a, b| a.position_m.norm().total_cmp(&b.position_m.norm()))
                .unwrap();
            assert!(
                (centre.displacement_m.y - 0.1e-3).abs() < 0.01e-3,
                "{source:?}: {:?}",
                centre.displacement_m
            );
            assert!(frame.image_of(finger).iter().any(|&b| b > 100));
        }
    }
}

#[test]
fn with_a_load_cell_the_force_comes_at_250_hz_and_images_at_25() {
    let model = GelSightModel {
        load_cell_rate_hz: 250.0,
        load_cell_noise_n: 0.0,
        markers: MarkerSource::True,
        ..GelSightModel::default()
    };
    let mut sensor = SimGelSight::new(model);
    let spec = sensor.spec();
    assert_eq!(spec.sample_rate_hz, 250.0);
    assert_eq!(spec.taxels_per_finger, 1);
    let mut feed = attach_feed(&mut sensor, 2, 9).unwrap();
    // Two frames read in turn, as the pipeline does: each read fills every channel.
    let mut frames = [TactileFrame::for_spec(&spec), TactileFrame::for_spec(&spec)];
    let (mut fresh, mut images, mut last_image) = (0, 0, None);
    let mut last_pixels: Vec<u8> = Vec::new();
    for ms in 0..=400 {
        let t = Time::from_millis(ms);
        feed.publish_with(t, |s| {
            s.stamp = t;
            s.fingers.iter_mut().for_each(|c| *c = pressed(ms));
        });
        let frame = &mut frames[fresh % 2];
        if sensor.read(t, frame).unwrap() == ReadStatus::Fresh {
            fresh += 1;
            // The load cell reads this instant's normal force on both jaws.
            for finger in 0..2 {
                let f = frame.taxels_of(finger)[0];
                assert!((f.z - pressed(ms).normal_force_n).abs() < 1e-12 && f.x == 0.0);
            }
            if last_image != Some(frame.image_sequence) {
                last_image = Some(frame.image_sequence);
                images += 1;
                assert_eq!(frame.image_stamp, t, "an image at {ms} ms");
                assert_eq!(ms % 40, 0, "images at the camera's instants only");
                last_pixels = frame.images.clone();
            } else {
                assert!(
                    frame.images == last_pixels,
                    "{ms} ms: the latest image again"
                );
            }
        }
    }
    assert_eq!(fresh, 101, "0, 4, …, 400 ms");
    assert_eq!(images, 11, "0, 40, …, 400 ms");
    // A load cell slower than the camera is refused when built.
    let slow = GelSightModel {
        load_cell_rate_hz: 10.0,
        ..GelSightModel::default()
    };
    let e = gentlegrip_core::SensorParams::build(
        &slow,
        &gentlegrip_core::BuildContext::new(&gentlegrip_core::FileBase::WorkingDir),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("load_cell_rate_hz"), "{e}");
}

#[test]
fn a_three_axis_load_cell_reads_the_shear_as_well() {
    for shear in [false, true] {
        let model = GelSightModel {
            load_cell_rate_hz: 100.0,
            load_cell_noise_n: 0.0,
            load_cell_shear: shear,
            markers: MarkerSource::True,
            ..GelSightModel::default()
        };
        let mut sensor = SimGelSight::new(model);
        let spec = sensor.spec();
        let mut feed = attach_feed(&mut sensor, 2, 9).unwrap();
        let mut frame = TactileFrame::for_spec(&spec);
        let contact = FingerContact {
            shear_force_n: Vector2::new(0.2, -0.7),
            ..pressed(500)
        };
        let t = Time::from_millis(10);
        feed.publish_with(t, |s| {
            s.stamp = t;
            s.fingers.iter_mut().for_each(|c| *c = contact);
        });
        assert_eq!(sensor.read(t, &mut frame).unwrap(), ReadStatus::Fresh);
        for finger in 0..2 {
            let f = frame.taxels_of(finger)[0];
            let want = if shear { (0.2, -0.7) } else { (0.0, 0.0) };
            assert_eq!((f.x, f.y), want, "shear {shear}");
            assert!((f.z - contact.normal_force_n).abs() < 1e-12);
        }
    }
    // The shear of no load cell is a mistake, refused when built.
    let nothing = GelSightModel {
        load_cell_shear: true,
        ..GelSightModel::default()
    };
    let e = gentlegrip_core::SensorParams::build(
        &nothing,
        &gentlegrip_core::BuildContext::new(&gentlegrip_core::FileBase::WorkingDir),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("load_cell_shear"), "{e}");
}

#[test]
fn a_world_with_too_few_fingers_or_a_bad_contact_is_an_error() {
    let mut sensor = SimGelSight::new(GelSightModel::default());
    let mut frame = TactileFrame::for_spec(&sensor.spec());
    assert_eq!(
        sensor.read(Time::ZERO, &mut frame).unwrap_err().kind(),
        ErrorKind::NotStarted
    );
    let _feed = attach_feed(&mut sensor, 1, 1).unwrap();
    let e = sensor.read(Time::ZERO, &mut frame).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidData);
    let mut sensor = SimGelSight::new(GelSightModel::default());
    let mut feed = attach_feed(&mut sensor, 2, 1).unwrap();
    feed.publish_with(Time::ZERO, |s| {
        s.fingers[1] = FingerContact {
            indentation_m: f64::NAN,
            pad_indentation_m: f64::NAN,
            ..pressed(500)
        };
    });
    let e = sensor.read(Time::ZERO, &mut frame).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidData);
}

#[test]
fn markers_too_faint_for_the_tracker_are_refused_at_start() {
    let mut sensor = SimGelSight::new(GelSightModel {
        marker_darkness: 0.01,
        ..GelSightModel::default()
    });
    let e = attach_feed(&mut sensor, 2, 1).err().unwrap();
    assert!(
        matches!(e.kind(), ErrorKind::OutOfRange | ErrorKind::InvalidData),
        "{e}"
    );
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("gentlegrip-gelsight-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn frames_written_as_png_read_back_byte_for_byte_in_name_order() {
    let dir = scratch("png");
    let model = GelSightModel::default();
    let mut renderer = GelRenderer::new(&model, 3);
    let mut frames = Vec::new();
    for k in 0..3 {
        let mut rgb = vec![0; renderer.frame_bytes()];
        let mut markers = vec![[0.0; 2]; 63];
        renderer
            .render(&pressed(400 * k), &mut rgb, &mut markers)
            .unwrap();
        write_png(&dir.join(format!("frame-{k:03}.png")), 320, 240, &rgb).unwrap();
        frames.push(rgb);
    }
    std::fs::write(dir.join("notes.txt"), "not a frame").unwrap();
    let mut camera = PngFolder::open(&dir, 25.0).unwrap();
    assert_eq!(camera.len(), 3);
    let mut rgb = vec![0; camera.image_spec().bytes()];
    for (k, want) in frames.iter().enumerate() {
        let info = camera.next_frame(&mut rgb).unwrap().unwrap();
        assert_eq!(info.sequence, k as u64);
        assert_eq!(info.stamp, Time::from_millis(40 * k as u64));
        assert!(rgb == *want, "frame {k}");
    }
    assert!(camera.next_frame(&mut rgb).unwrap().is_none());
    assert!(matches!(
        camera.next_frame(&mut rgb[1..]),
        Err(CameraError::Buffer { .. })
    ));
}

#[test]
fn bad_folders_and_files_are_typed_errors() {
    let dir = scratch("bad");
    let e = PngFolder::open(&dir, 25.0).unwrap_err();
    assert!(matches!(e, CameraError::Empty { .. }), "{e}");
    assert_eq!(e.kind(), ErrorKind::OutOfRange);
    let e = PngFolder::open(&dir.join("missing"), 25.0).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Disconnected, "{e}");
    std::fs::write(dir.join("a.png"), b"not a png at all").unwrap();
    let e = PngFolder::open(&dir, 25.0).unwrap_err();
    assert!(matches!(e, CameraError::Format { .. }), "{e}");
    // Frames of two sizes.
    std::fs::remove_file(dir.join("a.png")).unwrap();
    write_png(&dir.join("a.png"), 4, 2, &[9; 24]).unwrap();
    write_png(&dir.join("b.png"), 2, 2, &[9; 12]).unwrap();
    let mut camera = PngFolder::open(&dir, 25.0).unwrap();
    let mut rgb = vec![0; 24];
    camera.next_frame(&mut rgb).unwrap().unwrap();
    let e = camera.next_frame(&mut rgb).unwrap_err();
    assert!(
        matches!(e, CameraError::WrongSize { got_width: 2, .. }),
        "{e}"
    );
    assert!(matches!(
        PngFolder::open(&dir, 0.0),
        Err(CameraError::Format { .. })
    ));
    assert!(write_png(&dir.join("c.png"), 2, 2, &[0; 5]).is_err());
}
