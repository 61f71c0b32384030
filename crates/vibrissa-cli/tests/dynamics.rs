//! The modal-dynamics commands as a user runs them: `shock`, `wavefront`, `whisk`.

use std::process::Command;

fn vibrissa(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vibrissa"))
        .args(args)
        .output()
        .expect("run vibrissa");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = vibrissa(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}\n{out}"))
}

const SHOCK: [&str; 11] = [
    "shock",
    "--whisker",
    "artificial",
    "--experiment",
    "fixed",
    "--contact",
    "0.44",
    "--modes",
    "30",
    "--duration",
    "10ms",
];

#[test]
fn shock_is_linear_in_velocity_and_its_delays_are_not() {
    // §3.3.2: ΔṀ ∝ V while τ does not depend on V (the model is linear).
    let mut a: Vec<&str> = SHOCK.to_vec();
    a.extend(["--velocity", "0.5", "--json"]);
    let mut b: Vec<&str> = SHOCK.to_vec();
    b.extend(["--velocity", "100cm/s", "--json"]);
    let (va, vb) = (json(&a), json(&b));
    let r =
        vb["delta_mdot_Nm_per_s"].as_f64().unwrap() / va["delta_mdot_Nm_per_s"].as_f64().unwrap();
    assert!((r - 2.0).abs() < 1e-9, "{r}");
    for key in ["t_mdot_plus_s", "t_mdot_minus_s"] {
        assert_eq!(va[key], vb[key], "{key}");
    }
    for key in [
        "delta_mdot_Nm_per_s",
        "mdot_plus_Nm_per_s",
        "mdot_minus_Nm_per_s",
        "torque_rate",
    ] {
        assert!(va[key].as_f64().is_some_and(f64::is_finite), "{key}");
    }
    assert!(va["torque_rate"].as_f64().unwrap() > 0.0);
}

#[test]
fn shock_table_has_the_columns_and_starts_at_the_shock() {
    let dir = std::env::temp_dir().join(format!("vibrissa-shock-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("shock.csv");
    let mut a: Vec<&str> = SHOCK.to_vec();
    a.extend([
        "--velocity",
        "0.689",
        "--rate",
        "25kHz",
        "--out",
        out.to_str().unwrap(),
    ]);
    let (code, _, err) = vibrissa(&a);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,torque_Nm,torque_qs_Nm,torque_dyn_Nm,dtorque_dt_Nm_per_s,curvature_per_m"
    );
    assert!(lines.next().unwrap().starts_with("0.0,0.0,"));
    assert_eq!(text.lines().count(), 1 + 251);
}

#[test]
fn rotating_shock_and_bad_input() {
    let v = json(&[
        "shock",
        "--whisker",
        "rat-c1",
        "--experiment",
        "rotating",
        "--contact",
        "0.5",
        "--angular-velocity",
        "2",
        "--json",
    ]);
    assert!(v["torque_rate"].as_f64().unwrap() > 0.0);
    for args in [
        vec!["shock", "--whisker", "artificial", "--contact", "0.44"],
        vec![
            "shock",
            "--whisker",
            "artificial",
            "--contact",
            "0.44",
            "--velocity",
            "0",
        ],
        vec![
            "shock",
            "--whisker",
            "artificial",
            "--contact",
            "1.1",
            "--velocity",
            "1",
        ],
        vec![
            "shock",
            "--whisker",
            "artificial",
            "--contact",
            "0.44",
            "--velocity",
            "1",
            "--rate",
            "-5",
        ],
        vec![
            "shock",
            "--whisker",
            "artificial",
            "--contact",
            "0.44",
            "--velocity",
            "1",
            "--offset",
            "1.5",
        ],
        vec![
            "shock",
            "--whisker",
            "artificial",
            "--experiment",
            "rotating",
            "--contact",
            "0.44",
            "--velocity",
            "1",
        ],
    ] {
        let (code, _, err) = vibrissa(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn wavefront_speed_scales_with_alpha_sqrt_e_over_rho() {
    // §3.3.1: by dimensional analysis V_w ∝ α√(E/ρ); over the same fraction of the travel the ratio of
    // the two whiskers' speeds is that of their scales (2.65 for Table 1).
    let a = json(&[
        "wavefront",
        "--whisker",
        "artificial",
        "--contact",
        "0.2",
        "--velocity",
        "0.99",
        "--modes",
        "100",
        "--points",
        "500",
        "--json",
    ]);
    let r = json(&[
        "wavefront",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.2",
        "--velocity",
        "0.99",
        "--modes",
        "100",
        "--points",
        "500",
        "--rate",
        "10kHz",
        "--json",
    ]);
    let (sa, sr) = (
        a["speed_m_per_s"].as_f64().unwrap(),
        r["speed_m_per_s"].as_f64().unwrap(),
    );
    let scale = a["wave_speed_scale_m_per_s"].as_f64().unwrap()
        / r["wave_speed_scale_m_per_s"].as_f64().unwrap();
    assert!(
        ((sa / sr) / scale - 1.0).abs() < 0.15,
        "{sa} / {sr} vs {scale}"
    );
}

#[test]
fn whisk_sigma_w_near_the_paper() {
    let v = json(&[
        "whisk",
        "--whisker",
        "rat-c1",
        "--tip",
        "0.05",
        "--frequency",
        "15",
        "--amplitude",
        "10deg",
        "--modes",
        "20",
        "--json",
    ]);
    let s = v["sigma_w_Nm"].as_f64().unwrap();
    assert!(s > 3e-8 && s < 3e-7, "{s}");
    assert!((v["amplitude_Nm"].as_f64().unwrap() / s - std::f64::consts::SQRT_2).abs() < 1e-9);
    let (code, _, err) = vibrissa(&["whisk", "--whisker", "rat-c1", "--amplitude", "100deg"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("amplitude"), "{err}");
}

#[test]
fn whisk_against_an_object_reports_events_and_the_filtered_torque() {
    let dir = std::env::temp_dir().join(format!("vibrissa-whisk-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run.csv");
    let v = json(&[
        "whisk",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.5",
        "--phase",
        "0.3",
        "--duration",
        "0.15",
        "--rate",
        "20kHz",
        "--modes",
        "12",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let events = v["events"].as_array().unwrap();
    assert!(events.len() >= 3, "{events:?}");
    assert_eq!(events[0]["kind"], "contact");
    assert_eq!(events[1]["kind"], "detach");
    // The first contact of a steady run is at φ_c = 0.3·φ0.
    assert!((events[0]["angle_rad"].as_f64().unwrap() - 0.3 * 10f64.to_radians()).abs() < 1e-9);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("time_s,angle_rad,torque_Nm,torque_filtered_Nm,in_contact\n"),
        "{}",
        &text[..80]
    );
    let (code, _, err) = vibrissa(&[
        "whisk",
        "--whisker",
        "rat-c1",
        "--contact",
        "0.5",
        "--phase",
        "-1.2",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("phase"), "{err}");
}
