//! Completeness on one scene: at every STEP seconds, RRT* (two seeds) against
//! a fresh GTVP, judged by the shared rule and the independent dense check
//! (`gtvp::stress::check_instant`). Prints the counts and the instants where
//! GTVP missed a path.
//!
//! `cargo run --example completeness -- five_obstacles_200 2`
use gtvp::scene::Setup;
use gtvp::stress::check_instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "five_obstacles_200".into());
    let step: f64 = args.next().map_or(Ok(2.0), |s| s.parse())?;
    let setup = Setup::load(&name, None)?;
    let scene = &setup.scene;
    let (mut instants, mut reference, mut found, mut guided, mut silent) = (0, 0, 0, 0, 0);
    let mut t = 0.0;
    while t <= scene.duration + 1e-9 {
        let i = check_instant(&setup, t)?;
        instants += 1;
        reference += usize::from(i.reference_found);
        found += usize::from(i.reference_found && i.gtvp_valid);
        guided += usize::from(i.gtvp_method.as_deref() == Some("guided"));
        silent += usize::from(i.silent_violation);
        if i.reference_found && !i.gtvp_valid {
            println!("t = {t:.1} s: GTVP missed a path RRT* found");
        }
        t += step;
    }
    println!(
        "{name}: {instants} instants, RRT* found {reference}, GTVP valid there {found}, guided {guided}, silent violations {silent}"
    );
    Ok(())
}
