//! What README states about the controller's constants is what the code
//! uses: the numbers are quoted from `sim::controller`, not copied by hand.

use gtvp::sim::controller::{HOLD_BUFFER, JUMP_LIMIT};

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).expect("README.md")
}

#[test]
fn readme_quotes_the_hold_buffer_and_jump_limit_the_controller_uses() {
    let text = readme().split_whitespace().collect::<Vec<_>>().join(" ");
    let hold = format!("safety distance plus {:.0} mm", HOLD_BUFFER * 1e3);
    let jump = format!("jump by more than {:.0} mm", JUMP_LIMIT * 1e3);
    let held = format!("holds while it stays {:.0} mm clear", HOLD_BUFFER * 1e3);
    for quote in [hold, jump, held] {
        assert!(text.contains(&quote), "README should say `{quote}`");
    }
}
