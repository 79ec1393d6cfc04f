//! The ParaView scripts of `paraview/` run headless under `pvbatch` (inside `xvfb-run`) on a
//! short vessel run and save non-trivial PNGs; the state file they write loads back. Skipped,
//! with the reason printed, only when `pvbatch` or `xvfb-run` is not installed (`.ci/run`
//! installs both from Debian).

use std::path::Path;
use std::process::Command;

fn installed(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Runs `pvbatch SCRIPT ARG` for each pair inside one `xvfb-run` session (one X server for
/// all: starting several in a row can race for a display number).
fn pvbatch(calls: &[(&str, &Path)]) {
    let script: Vec<String> = calls
        .iter()
        // Each call up to three times, 2 s apart, inside the one session: pvbatch's first GL
        // connection to a just-started Xvfb sometimes fails ("bad X server connection") on
        // this machine, in one CI run on three sessions in a row.
        .map(|(s, a)| {
            format!(
                "ok=0; for i in 1 2 3; do pvbatch '{s}' '{}' && {{ ok=1; break; }}; sleep 2; done; [ $ok = 1 ] || exit 1",
                a.display()
            )
        })
        .collect();
    let attempt = || {
        Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 1280x1024x24", "sh", "-c"])
            .arg(script.join("\n"))
            .output()
            .expect("run pvbatch")
    };
    let mut out = attempt();
    // `xvfb-run -a` picks a free display number by looking, not by locking: another X server
    // starting at the same moment (a parallel test run) can take it; on a loaded machine the
    // server has also refused the first GL connection ("bad X server connection", seen twice
    // in a row in one CI run, 2026-12-20). Up to two more tries, a little apart.
    for retry in 1..=2 {
        if out.status.success() {
            break;
        }
        eprintln!(
            "pvbatch failed (try {retry} of 2 more): {}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::thread::sleep(std::time::Duration::from_secs(3 * retry));
        out = attempt();
    }
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Width, height and number of distinct colours of a PNG.
fn png_stats(path: &Path) -> (u32, u32, usize) {
    let file = std::fs::File::open(path).unwrap_or_else(|_| panic!("{path:?} missing"));
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let colours: std::collections::HashSet<&[u8]> = buf[..info.buffer_size()]
        .chunks(info.color_type.samples())
        .collect();
    (info.width, info.height, colours.len())
}

#[test]
fn paraview_scripts_save_the_field_figures() {
    for tool in ["pvbatch", "xvfb-run"] {
        if !installed(tool) {
            eprintln!(
                "skipped: {tool} is not installed (apt-get install paraview python3-paraview xvfb)"
            );
            return;
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let status = Command::new(env!("CARGO_BIN_EXE_ibvessel"))
        .args(["run", "cases/normal_quick.toml", "--quiet"])
        .args(["--set", "time.period=0.1", "--set", "time.cycles=1"])
        .args([
            "--set",
            "output.fields_every=0.01",
            "--set",
            "output.plots=false",
        ])
        .arg("--out")
        .arg(&run)
        .status()
        .unwrap();
    assert!(status.success());
    // The state file written by make_state.py must load back with both series: checked in
    // the same X session (a second `xvfb-run` right after the first failed to connect three
    // times in a row in CI, 2026-12-20).
    let check = dir.path().join("load_state.py");
    std::fs::write(
        &check,
        "import sys\nfrom paraview import simple as pv\npv.LoadState(sys.argv[1])\nnames = sorted(k[0] for k in pv.GetSources().keys())\nassert names == ['fields.pvd', 'regions.vtp', 'walls.pvd'], names\n",
    )
    .unwrap();
    let state = run.join("ibvessel.pvsm");
    let mut calls: Vec<(&str, &Path)> = [
        "paraview/vorticity_panels.py",
        "paraview/pressure_panels.py",
        "paraview/velocity_glyphs.py",
        "paraview/wall_panels.py",
        "paraview/make_state.py",
    ]
    .map(|s| (s, run.as_path()))
    .to_vec();
    calls.push((check.to_str().unwrap(), &state));
    pvbatch(&calls);
    let figures = run.join("plots/paraview");
    let mut names: Vec<String> = Vec::new();
    for field in ["vorticity", "pressure_mmHg", "velocity"] {
        names.extend((0..6).map(|k| format!("{field}_{k}.png")));
    }
    names.extend(["wall_wss.png".into(), "wall_stretch.png".into()]);
    for name in &names {
        let (w, h, colours) = png_stats(&figures.join(name));
        assert_eq!((w, h), (1000, 1000), "{name}");
        assert!(colours > 50, "{name}: {colours} colours");
    }
    // Six different instants: the panels differ.
    let a = std::fs::read(figures.join("vorticity_0.png")).unwrap();
    let b = std::fs::read(figures.join("vorticity_3.png")).unwrap();
    assert_ne!(a, b);
}
