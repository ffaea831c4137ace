//! From a slider change to the re-solved trial on screen, for the default 175-frame trial:
//! the app's own path (a new ϑ requested from the background solver, the solve of every frame,
//! the scene at the cursor, and one 1280×720 frame of the viewport drawn by the renderer).
//!
//! `cargo bench --bench app`

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use shoulderlab::app::{Settings, ShoulderApp};
use shoulderlab::render::Offscreen;

fn bench(c: &mut Criterion) {
    let mut app = ShoulderApp::with_settings(Settings::default(), None);
    assert!(app.wait_for_solve(Duration::from_secs(300)));
    let mut gpu = match Offscreen::new() {
        Ok(g) => g,
        Err(e) => {
            eprintln!("skipping the app benchmark: {e}");
            return;
        }
    };
    gpu.annotate = false;
    let mut g = c.benchmark_group("app");
    g.sample_size(10);
    let mut theta = 1.0;
    g.bench_function("slider_change_to_resolved_frame_on_screen", |b| {
        b.iter(|| {
            // Alternate between two values so that every iteration is a real change.
            theta = if theta == 1.0 { 0.7 } else { 1.0 };
            let mut s = app.settings.scenario.clone();
            s.theta = theta;
            app.set_scenario(s);
            assert!(app.wait_for_solve(Duration::from_secs(300)));
            let scene = app.scene(16.0 / 9.0).expect("scene");
            gpu.render(&scene, 1280, 720).expect("render")
        })
    });
    g.finish();
}

/// One frame of the whole app (egui layout, the 3D view, egui's tessellation and painting, and
/// the readback of the window, which a real frame presents instead) at 1280×720 on the
/// machine's adapter, with nothing re-solving: idle (the picture unchanged: the view is not
/// redrawn) and orbiting (the camera turns every frame: the view is redrawn, 4× MSAA).
fn frames(c: &mut Criterion) {
    use egui_kittest::Harness;
    let mut h = Harness::builder()
        .with_size([1280.0, 720.0])
        .wgpu()
        .build_eframe(|cc| ShoulderApp::new(cc));
    assert!(h.state_mut().wait_for_solve(Duration::from_secs(300)));
    h.run_steps(3);
    let mut g = c.benchmark_group("app_frame");
    g.sample_size(20);
    g.bench_function("idle_1280x720", |b| {
        b.iter(|| {
            h.step();
            h.render().expect("render")
        })
    });
    // The app's own work of an idle frame (layout, plots, the view reused), without egui's
    // painting and the readback.
    g.bench_function("idle_1280x720_ui_only", |b| b.iter(|| h.step()));
    let mut camera = h.state().last_camera().unwrap_or_default();
    g.bench_function("orbit_1280x720", |b| {
        b.iter(|| {
            camera.yaw += 0.01;
            h.state_mut().camera = Some(camera);
            h.step();
            h.render().expect("render")
        })
    });
    g.finish();
}

criterion_group!(benches, bench, frames);
criterion_main!(benches);
