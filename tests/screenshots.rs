//! `docs/screenshots.sh` makes the README's pictures where the Rerun viewer
//! (rerun-sdk 0.36.3) and a Vulkan driver are installed; elsewhere the test
//! says it is skipped (CI installs neither: the pictures are committed).

use std::process::Command;

fn viewer_installed() -> Result<(), String> {
    let version = Command::new("rerun")
        .arg("--version")
        .output()
        .map_err(|_| "no `rerun` on the PATH (pip install rerun-sdk==0.36.3)".to_string())?;
    let text = String::from_utf8_lossy(&version.stdout);
    if !text.contains("0.36.3") {
        return Err(format!("`rerun --version` is not 0.36.3: {}", text.trim()));
    }
    let lavapipe = std::fs::read_dir("/usr/share/vulkan/icd.d")
        .map(|d| {
            d.flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with("lvp_icd"))
        })
        .unwrap_or(false);
    if !lavapipe {
        return Err("no software Vulkan (Debian's mesa-vulkan-drivers)".into());
    }
    Ok(())
}

/// Width and height from a PNG's header.
fn png_size(bytes: &[u8]) -> Option<(u32, u32)> {
    let ihdr = bytes.get(16..24)?;
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (bytes.starts_with(b"\x89PNG")).then(|| (be(&ihdr[..4]), be(&ihdr[4..])))
}

#[test]
fn the_picture_script_makes_both_pictures_where_the_viewer_is_installed() {
    if let Err(why) = viewer_installed() {
        println!("skipped: {why}");
        return;
    }
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("screenshots");
    let status = Command::new(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/screenshots.sh"))
        .arg(&out)
        .env("GTVP_BIN", env!("CARGO_BIN_EXE_gtvp"))
        .status()
        .expect("the script runs");
    assert!(status.success(), "docs/screenshots.sh failed");
    for name in ["five_obstacles.png", "crossing.png"] {
        let bytes = std::fs::read(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let (w, h) = png_size(&bytes).unwrap_or_else(|| panic!("{name} is not a PNG"));
        // The 1600x900 window without the viewer's top bar (about 30 px).
        assert!(w == 1600 && (840..900).contains(&h), "{name} is {w}x{h}");
        assert!(
            bytes.len() > 100_000,
            "{name} is nearly empty: {} bytes",
            bytes.len()
        );
    }
}
