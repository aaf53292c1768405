//! Bad run configurations: each error names the field and its allowed range.

use grainflow::pipeline::{is_user_error, parse_run_config};

const GOOD: &str = r#"(
    scene: Channel2d(n: 100, width: 20.0, length: 500.0, beta_w: -0.9, e_w: 1.0, g: 0.0001),
    model: (e_n: 0.99, tc: 0.0, dr_tol: None, init: Random),
    length: (transient_cpp: 10.0, detect_plateau: false, max_transient_cpp: 10.0,
             sample_cpp: 10.0, snapshot_every_cpp: 1.0, batches: 10),
    observe: (series: true, channel_bins: None, spectrum: None, radial_bins: None,
              axial_bins: None, collision_intervals: false),
)"#;

fn annulus(r_in: f64, r_out: f64) -> String {
    GOOD.replace(
        "Channel2d(n: 100, width: 20.0, length: 500.0, beta_w: -0.9, e_w: 1.0, g: 0.0001)",
        &format!("Annulus2d(n: 100, r_in: {r_in}, r_out: {r_out}, omega_in: 0.1, t_wall: 1.0, outer: Thermal)"),
    )
}

fn error_of(text: &str) -> String {
    let e = parse_run_config("test.ron", text).expect_err("must be rejected");
    assert!(is_user_error(&e), "must map to exit code 2: {e:#}");
    let msg = format!("{e:#}");
    assert!(!msg.contains('\n'), "one line: {msg}");
    msg
}

#[test]
fn good_config_parses() {
    parse_run_config("good.ron", GOOD).unwrap();
}

#[test]
fn missing_field_is_named() {
    let e = error_of(&GOOD.replace("e_n: 0.99, ", ""));
    assert!(e.contains("e_n"), "{e}");
}

#[test]
fn out_of_range_fields_name_field_and_range() {
    let cases = [
        (GOOD.replace("e_n: 0.99", "e_n: 1.5"), "e_n", "(0, 1]"),
        (GOOD.replace("e_n: 0.99", "e_n: 0.0"), "e_n", "(0, 1]"),
        (
            GOOD.replace("beta_w: -0.9", "beta_w: -1.2"),
            "beta_w",
            "[-1, 1]",
        ),
        (GOOD.replace("n: 100", "n: 0"), "n", "1 to 5e7"),
        (GOOD.replace("width: 20.0", "width: -3.0"), "width", "> 1"),
        (
            GOOD.replace("length: 500.0", "length: -500.0"),
            "length",
            ">= 5",
        ),
        (GOOD.replace("n: 100", "n: 100000"), "nu_av", "below 0.85"),
        (annulus(50.0, 40.0), "r_out", "> r_in + 1"),
        (annulus(50.0, 50.0), "r_out", "> r_in + 1"),
        (annulus(-5.0, 40.0), "r_in", "> 0"),
    ];
    for (text, field, range) in cases {
        let e = error_of(&text);
        assert!(
            e.contains(field) && e.contains(range),
            "expected {field} {range}: {e}"
        );
    }
}
