//! `kiln-editor [GRAPH] [SCENE]`: the editor on a graph and a scene, `forward_plus` on the
//! courtyard by default. Without a display it says how to run it under Xvfb.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args = match kiln_editor::args::parse(std::env::args().skip(1)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if !kiln_editor::window::has_display() {
        eprintln!(
            "error: no display (DISPLAY and WAYLAND_DISPLAY are unset). To run the editor without one:\n  \
             apt-get install -y xvfb && Xvfb :99 & DISPLAY=:99 kiln-editor {} {}\n\
             or render headless: kiln render {} {} -o frame.png",
            args.graph.display(),
            args.scene.display(),
            args.graph.display(),
            args.scene.display()
        );
        return ExitCode::from(3);
    }
    match kiln_editor::window::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
