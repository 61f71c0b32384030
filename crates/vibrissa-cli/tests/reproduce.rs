//! `vibrissa reproduce` as a user runs it: every figure file, the report pages and a complete summary.

use std::path::{Path, PathBuf};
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

fn temp_dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "vibrissa-cli-reproduce-{test}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const PANELS: [&str; 10] = [
    "table2-fixed",
    "table2-rotating",
    "fig4d",
    "fig5e",
    "fig6a",
    "fig6b",
    "fig6c",
    "fig6d",
    "fig7a",
    "fig7b",
];

const KEYS: [&str; 12] = [
    "tau_t_mdot_plus_s",
    "tau_t_mdot_minus_s",
    "delta_mdot_per_velocity_N",
    "wave_speed_artificial_m_per_s",
    "wave_speed_rat_c1_m_per_s",
    "wave_speed_ratio_measured",
    "wave_speed_ratio_expected",
    "sigma_w_rat_c1_Nm",
    "k_artificial_Nm2",
    "f0_h1_hz",
    "f0_h2_hz",
    "f0_h3_hz",
];

fn check_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{} is not a PNG",
        path.display()
    );
}

fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.contains("<svg") && text.trim_end().ends_with("</svg>"),
        "{} is not an SVG",
        path.display()
    );
}

#[test]
fn quick_run_writes_every_figure_the_pages_and_a_finite_summary() {
    let dir = temp_dir("quick");
    let out = dir.join("report");
    let (code, stdout, err) = vibrissa(&["reproduce", "--out", out.to_str().unwrap(), "--quick"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("index.html"), "{stdout}");
    for p in PANELS {
        check_png(&out.join(format!("{p}.png")));
        check_svg(&out.join(format!("{p}.svg")));
    }
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    // Self-contained: every panel embedded, nothing loaded from elsewhere.
    assert_eq!(
        html.matches("src=\"data:image/png;base64,iVBORw0KGgo")
            .count(),
        PANELS.len()
    );
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(html.contains("Fig. 8–10") && html.contains("Absent in this version"));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    for p in PANELS {
        assert!(md.contains(&format!("({p}.png)")), "report.md lacks {p}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in KEYS {
        let v = summary["values"][k].as_f64();
        assert!(
            v.is_some_and(f64::is_finite),
            "{k}: {:?}",
            summary["values"][k]
        );
    }
    let rows = summary["rows"].as_array().unwrap();
    assert_eq!(rows.len(), KEYS.len());
    for r in rows {
        for field in ["paper", "tolerance", "ours"] {
            assert!(r[field].as_f64().is_some_and(f64::is_finite), "{r}");
        }
        assert!(r["agrees"].is_boolean(), "{r}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn only_writes_the_named_figures_and_rejects_unknown_names() {
    let dir = temp_dir("only");
    let out = dir.join("r");
    let (code, _, err) = vibrissa(&[
        "reproduce",
        "--out",
        out.to_str().unwrap(),
        "--quick",
        "--only",
        "fig4d,table2",
    ]);
    assert_eq!(code, 0, "{err}");
    check_png(&out.join("fig4d.png"));
    check_svg(&out.join("table2-fixed.svg"));
    assert!(!out.join("fig7a.png").exists());
    assert!(out.join("summary.json").exists());

    let (code, _, err) = vibrissa(&[
        "reproduce",
        "--out",
        out.to_str().unwrap(),
        "--only",
        "fig4d,fig9,nope",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("fig9") && err.contains("nope"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
