//! The editor in a real window (under Xvfb in CI): it starts on the default graph and
//! scene, renders frames, writes the window's pixels, and every panel drew something.

mod support;

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn the_editor_opens_the_defaults_in_a_window_and_every_panel_draws() {
    let out = support::workspace().join("target/editor-tests/window.png");
    run_editor(&["--exit-after-frames", "5"], &out);
    check_every_panel_drew(&out);
}

#[test]
fn a_lost_device_closes_the_window_and_the_editor_opens_again_on_a_new_one() {
    let out = support::workspace().join("target/editor-tests/window_device_lost.png");
    let stderr = run_editor(
        &[
            "--lose-device-after-frames",
            "3",
            "--exit-after-frames",
            "8",
        ],
        &out,
    );
    assert!(
        stderr.contains("opening the editor again on a new one"),
        "the device was not lost and replaced: {stderr}"
    );
    // Taken after the loss, in the second window, on the new device.
    check_every_panel_drew(&out);
}

/// One editor window at a time: two opening at once on Xvfb were seen to be refused a
/// connection to the X server (1 start in 12).
static ONE_WINDOW_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Run the editor on the default graph and scene at 1280x720 with `args`, taking a
/// screenshot to `out`; returns what it wrote to stderr.
fn run_editor(args: &[&str], out: &Path) -> String {
    let _one = ONE_WINDOW_AT_A_TIME
        .lock()
        .unwrap_or_else(|p| p.into_inner());
    assert!(
        kiln_editor::window::has_display(),
        "this test needs a display: scripts/test.sh starts Xvfb and sets DISPLAY"
    );
    let _ = std::fs::remove_file(out);
    let mut child = Command::new(env!("CARGO_BIN_EXE_kiln-editor"))
        .current_dir(support::workspace())
        .args(["--size", "1280x720", "--screenshot"])
        .arg(out)
        .args(args)
        .stderr(Stdio::piped())
        .spawn()
        .expect("the editor starts");
    // Read on a thread, so a full pipe never blocks the editor.
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = pipe.read_to_string(&mut text);
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            panic!("the editor did not exit within 180 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let stderr = reader.join().unwrap();
    assert!(
        status.success(),
        "the editor exited with {status}: {stderr}"
    );
    stderr
}

/// The screenshot is of the whole window, every panel drew in it, and the viewport holds a
/// rendered frame.
fn check_every_panel_drew(out: &Path) {
    let shot = image::open(out)
        .expect("the screenshot was written")
        .to_rgba8();
    assert_eq!(shot.dimensions(), (1280, 720));
    let panels = std::fs::read_to_string(kiln_editor::app::panels_path(out))
        .expect("the panels were listed");
    let mut drawn = Vec::new();
    for line in panels.lines() {
        let parts: Vec<&str> = line.split_whitespace().collect();
        let [title, x0, y0, x1, y1] = parts[..] else {
            panic!("bad line `{line}`")
        };
        let [x0, y0, x1, y1] = [x0, y0, x1, y1].map(|v| v.parse::<u32>().unwrap());
        // Something drew in the panel: its pixels are not all one colour.
        let mut seen = std::collections::BTreeSet::new();
        for y in (y0..y1.min(shot.height())).step_by(3) {
            for x in (x0..x1.min(shot.width())).step_by(3) {
                seen.insert(shot.get_pixel(x, y).0);
            }
        }
        assert!(
            seen.len() > 8,
            "panel {title} is blank ({} colours)",
            seen.len()
        );
        drawn.push(title.to_string());
    }
    for panel in kiln_editor::dock::Panel::ALL {
        assert!(
            drawn.iter().any(|t| t == panel.title()),
            "{} did not draw: {drawn:?}",
            panel.title()
        );
    }
    // The viewport holds a rendered frame, not the panel's background: many colours.
    let viewport = panels.lines().find(|l| l.starts_with("Viewport ")).unwrap();
    let v: Vec<u32> = viewport
        .split_whitespace()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let mut colours = std::collections::BTreeSet::new();
    for y in (v[1] + 40..v[3] - 10).step_by(2) {
        for x in (v[0] + 10..v[2] - 10).step_by(2) {
            colours.insert(shot.get_pixel(x, y).0);
        }
    }
    assert!(
        colours.len() > 500,
        "the viewport shows no frame ({} colours)",
        colours.len()
    );
}
