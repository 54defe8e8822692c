//! A load counts its work as it goes (for the editor's progress bar) and lists every file
//! it read (for the editor's hot reload of a scene's models and textures).

use kiln_scene::{LoadProgress, load_with_progress};
use std::path::{Path, PathBuf};

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes")
}

fn canonical(paths: &[PathBuf]) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = paths
        .iter()
        .map(|p| std::fs::canonicalize(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect();
    v.sort();
    v.dedup();
    v
}

#[test]
fn the_helmets_scene_counts_its_models_images_and_map_and_lists_their_files() {
    let progress = LoadProgress::default();
    let scene = load_with_progress(&scenes().join("helmets.scene.ron"), &progress).unwrap();
    let (done, expected) = progress.counts();
    // Three model placements and the environment map, then every image the models hold
    // (FlightHelmet's 15, DamagedHelmet's 5, the lamp's).
    assert!(expected > 20, "only {expected} units counted");
    assert_eq!(
        done, expected,
        "the load ended with work still counted as to come"
    );
    let files = canonical(&scene.files);
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets");
    for wanted in [
        "gltf/FlightHelmet/glTF/FlightHelmet.gltf",
        "gltf/FlightHelmet/glTF/FlightHelmet.bin",
        "gltf/FlightHelmet/glTF/FlightHelmet_Materials_LensesMat_BaseColor.png",
        "gltf/DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
        "hdr/spiaggia_di_mondello_1k.hdr",
    ] {
        let path = std::fs::canonicalize(shared.join(wanted)).unwrap();
        assert!(files.contains(&path), "{wanted} is not among {files:#?}");
    }
    // The GLB's images are inside it: no file of theirs to watch.
    assert!(
        !files.iter().any(|f| f
            .starts_with(std::fs::canonicalize(shared.join("gltf/DamagedHelmet")).unwrap())
            && f.extension().is_some_and(|e| e == "png" || e == "jpg")),
        "{files:#?}"
    );
}

#[test]
fn the_courtyard_counts_its_one_texture_file_once() {
    let progress = LoadProgress::default();
    let scene = load_with_progress(&scenes().join("courtyard.scene.ron"), &progress).unwrap();
    assert_eq!(progress.counts(), (1, 1));
    assert_eq!(
        canonical(&scene.files),
        canonical(&[scenes().join("textures/checker.png")])
    );
}
