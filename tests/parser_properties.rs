//! Property tests (issue 17): the scene parser and the waveform reader return an error or a
//! value for any text, never panic. Few cases per property, so the suite stays fast.

use ibvessel::boundary::waveform::Waveform;
use ibvessel::scene::parse_scene;
use proptest::prelude::*;

const DEFAULT: &str = include_str!("../cases/default.toml");

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Values a key may be given: every TOML type, and the numbers that break arithmetic.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<i64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v:e}")),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("0".to_string()),
        Just("1e308".to_string()),
        "[a-z_]{0,8}".prop_map(|s| format!("\"{s}\"")),
        any::<bool>().prop_map(|b| b.to_string()),
        (any::<i32>(), any::<i32>()).prop_map(|(a, b)| format!("[{a}, {b}]")),
        Just("[]".to_string()),
        Just("{}".to_string()),
        Just("[".to_string()),
    ]
}

/// TOML-ish text: tables, keys, values, and stray characters.
fn tomlish() -> impl Strategy<Value = String> {
    let line = prop_oneof![
        "\\[[a-z_.]{0,12}\\]?",
        ("[a-z_.]{1,12}", value()).prop_map(|(k, v)| format!("{k} = {v}")),
        "[ -~]{0,30}",
        "\\PC{0,20}",
    ];
    prop::collection::vec(line, 0..20).prop_map(|lines| lines.join("\n"))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn scene_parser_never_panics_on_tomlish_text(text in tomlish()) {
        let _ = parse_scene(&text, "random.toml", &[]);
    }

    /// One line of cases/default.toml replaced by `key = value` (a key of the file, a new one
    /// or a dotted one), or deleted.
    #[test]
    fn scene_parser_never_panics_on_a_mutated_default(
        line in 0usize..64,
        key in prop_oneof!["[a-z_]{1,10}", Just("cells".to_string()), Just("dt".to_string()), Just("kernel".to_string()), Just("x".to_string())],
        v in value(),
        delete in any::<bool>(),
    ) {
        let mut lines: Vec<String> = DEFAULT.lines().map(str::to_string).collect();
        let k = line % lines.len();
        if delete {
            lines.remove(k);
        } else {
            lines[k] = format!("{key} = {v}");
        }
        let _ = parse_scene(&lines.join("\n"), "mutated.toml", &[]);
    }

    /// `--set KEY=VALUE` with random keys of the default's tables and random values.
    #[test]
    fn scene_parser_never_panics_on_random_overrides(
        table in prop_oneof![Just("domain"), Just("fluid"), Just("time"), Just("ib"), Just("wall"), Just("vessel"), Just("output"), Just("boundary.north")],
        key in prop_oneof!["[a-z_]{1,10}", Just("cells".to_string()), Just("dt".to_string()), Just("kind".to_string()), Just("x".to_string())],
        v in value(),
    ) {
        let set = format!("{table}.{key}={v}");
        let _ = parse_scene(DEFAULT, "<default>", &[set]);
    }

    #[test]
    fn waveform_reader_never_panics_on_random_csv(
        rows in prop::collection::vec(
            prop_oneof![
                (any::<f64>(), any::<f64>()).prop_map(|(t, v)| format!("{t},{v}")),
                (0u32..100, -1e3f64..1e3).prop_map(|(t, v)| format!("{},{v}", f64::from(t) * 0.01)),
                "[ -~]{0,20}",
                Just("t_s,velocity_cm_s".to_string()),
                Just("# comment, with a comma".to_string()),
                Just(String::new()),
            ],
            0..24,
        ),
        period in prop_oneof![Just(None), any::<f64>().prop_map(Some)],
    ) {
        let text = rows.join("\n");
        let _ = Waveform::parse(&text, "random.csv", period);
        let with_header = format!("t_s,velocity_cm_s\n{text}");
        let _ = Waveform::parse(&with_header, "random.csv", period);
    }
}
