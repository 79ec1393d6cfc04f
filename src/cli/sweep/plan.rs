//! The sweep's plan: `--vary KEY=V1,V2,...` parsed into axes, the keys checked against each
//! other and `--set`, and the axes expanded into variants, each with a folder name that is safe
//! on any file system and distinct from the others. Pure text work, apart from the runs, so its
//! rules can be tested without a scene.

use std::collections::{HashMap, HashSet};

use super::CliError;
use crate::scene::document::KeyPath;
use crate::scene::overrides::{check_key_size, shorten};

/// Longest variant folder name kept as is (file systems allow 255 bytes).
const MAX_NAME: usize = 200;

/// One `--vary KEY=V1,V2,...`.
#[derive(Debug)]
pub(super) struct Axis {
    pub(super) key: String,
    values: Vec<String>,
}

pub(super) fn parse_vary(text: &str) -> Result<Axis, CliError> {
    let bad = |m: String| CliError::input(format!("--vary {text}: {m}"));
    let Some((key, list)) = text.split_once('=') else {
        return Err(bad(
            "expected KEY=V1,V2,..., e.g. --vary fluid.viscosity=0.04,0.4".into(),
        ));
    };
    let key = key.trim();
    check_key_size(key).map_err(|m| CliError::input(format!("--vary {}: {m}", shorten(text))))?;
    let path = KeyPath::parse(key).ok_or_else(|| {
        bad(format!(
            "\"{key}\" is not a dotted key path such as fluid.viscosity"
        ))
    })?;
    let values = split_values(list).map_err(bad)?;
    let mut seen = HashMap::new();
    for v in &values {
        if let Some(first) = seen.insert(same_value(v), v) {
            let both = if first == v {
                String::new()
            } else {
                format!(" (as {first} and {v})")
            };
            return Err(bad(format!("the value {v} is given twice{both}")));
        }
    }
    Ok(Axis {
        key: path.to_string(),
        values,
    })
}

/// What makes two values of a `--vary` list the same run: their TOML value, numbers
/// compared as numbers (`0` and `0.0`, `1` and `1e0` ran the same variant twice); text that is
/// no TOML value by itself.
fn same_value(v: &str) -> String {
    match format!("v = {v}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
    {
        Some(toml::Value::Integer(i)) => format!("{:?}", i as f64),
        Some(toml::Value::Float(x)) => format!("{x:?}"),
        Some(other) => other.to_string(),
        None => v.trim().to_string(),
    }
}

/// Splits `V1,V2,...` at the commas outside brackets, braces and quotes, so TOML arrays and
/// tables (`[32, 128]`) are single values.
fn split_values(list: &str) -> Result<Vec<String>, String> {
    let mut values = Vec::new();
    let mut current = String::new();
    let mut depth = 0i32;
    let mut quote: Option<char> = None;
    for c in list.chars() {
        match quote {
            Some(q) => {
                if c == q {
                    quote = None;
                }
                current.push(c);
            }
            None => match c {
                '"' | '\'' => {
                    quote = Some(c);
                    current.push(c);
                }
                '[' | '{' => {
                    depth += 1;
                    current.push(c);
                }
                ']' | '}' => {
                    depth -= 1;
                    current.push(c);
                }
                ',' if depth <= 0 => values.push(std::mem::take(&mut current)),
                _ => current.push(c),
            },
        }
    }
    if quote.is_some() {
        return Err("a quoted value is not closed".into());
    }
    if depth != 0 {
        return Err("brackets or braces do not balance".into());
    }
    values.push(current);
    let values: Vec<String> = values.into_iter().map(|v| v.trim().to_string()).collect();
    if values.iter().any(String::is_empty) {
        return Err("an empty value (two commas in a row, or one at either end)".into());
    }
    Ok(values)
}

/// A key may be varied once, and not also fixed by `--set`.
pub(super) fn check_keys(axes: &[Axis], sets: &[String]) -> Result<(), CliError> {
    let mut seen = HashSet::new();
    for a in axes {
        if !seen.insert(a.key.as_str()) {
            return Err(CliError::input(format!(
                "--vary {}: the key is varied twice; give all its values in one --vary",
                a.key
            )));
        }
    }
    for s in sets {
        let key = s
            .split_once('=')
            .and_then(|(k, _)| KeyPath::parse(k.trim()))
            .map(|k| k.to_string());
        if let Some(key) = key.filter(|k| seen.contains(k.as_str())) {
            return Err(CliError::input(format!(
                "--set {s}: {key} is also given by --vary; drop one of them"
            )));
        }
    }
    Ok(())
}

/// One combination of values.
#[derive(Clone, Debug)]
pub(super) struct Variant {
    /// One value per axis, as typed.
    pub(super) values: Vec<String>,
    /// `key=value,key=value`, sanitised: the folder (and scene file) name.
    pub(super) name: String,
    /// The `--set` texts that make it.
    pub(super) overrides: Vec<String>,
}

/// The most variants one sweep makes: 10⁴ took 19 s and 10 000 scene files to plan, and a
/// product of three 100-value axes (10⁶) ran for half an hour before a single run started.
pub(super) const MAX_VARIANTS: usize = 10_000;

/// The Cartesian product, the first `--vary` varying slowest.
pub(super) fn variants(axes: &[Axis]) -> Result<Vec<Variant>, CliError> {
    let count = axes
        .iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
        .unwrap_or(usize::MAX);
    if count > MAX_VARIANTS {
        let sizes: Vec<String> = axes
            .iter()
            .map(|a| format!("{} ({})", a.key, a.values.len()))
            .collect();
        return Err(CliError::input(format!(
            "--vary: {} makes {} variants, more than the {MAX_VARIANTS} one sweep runs; split the study into several sweeps",
            sizes.join(" × "),
            crate::units::compact(count as f64)
        )));
    }
    let mut combos: Vec<Vec<String>> = vec![Vec::new()];
    for a in axes {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                a.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push(v.clone());
                    c
                })
            })
            .collect();
    }
    let mut taken: HashMap<String, usize> = HashMap::new();
    let mut out = Vec::with_capacity(combos.len());
    for (i, values) in combos.into_iter().enumerate() {
        let pairs: Vec<String> = axes
            .iter()
            .zip(&values)
            .map(|(a, v)| format!("{}={v}", a.key))
            .collect();
        let mut name = axes
            .iter()
            .zip(&values)
            .map(|(a, v)| format!("{}={}", sanitise(&a.key), sanitise(v)))
            .collect::<Vec<_>>()
            .join(",");
        if name.len() > MAX_NAME {
            // Sanitised names are ASCII, so any byte index is a character boundary.
            name.truncate(MAX_NAME);
            name.push_str(&format!("~{i}"));
        }
        if let Some(&j) = taken.get(&name) {
            let other: &Variant = &out[j];
            return Err(CliError::input(format!(
                "the variants {} and {} would share the folder name {name}; use values that differ in letters, digits or . _ + -",
                other.overrides.join(","),
                pairs.join(",")
            )));
        }
        taken.insert(name.clone(), i);
        out.push(Variant {
            values,
            name,
            overrides: pairs,
        });
    }
    Ok(out)
}

/// A value or key as a file-name part: quotes, brackets, braces and spaces dropped, anything
/// else outside `A-Za-z0-9._+-` replaced by `_`.
pub(super) fn sanitise(text: &str) -> String {
    let s: String = text
        .chars()
        .filter(|c| !matches!(c, '"' | '\'' | '[' | ']' | '{' | '}') && !c.is_whitespace())
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '+' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "_".into()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_given_twice_in_another_spelling_is_refused() {
        for (text, both) in [
            (
                "wall.damping=0,0.0",
                "the value 0.0 is given twice (as 0 and 0.0)",
            ),
            (
                "wall.damping=1,1e0",
                "the value 1e0 is given twice (as 1 and 1e0)",
            ),
            ("wall.damping=1,1", "the value 1 is given twice"),
            (
                "domain.cells=[32, 128],[32,128]",
                "given twice (as [32, 128] and [32,128])",
            ),
        ] {
            let e = parse_vary(text)
                .err()
                .map(|e| e.message)
                .unwrap_or_default();
            assert!(e.contains(both), "{text}: {e}");
        }
        assert!(parse_vary("wall.damping=0,0.5,1").is_ok());
        assert!(parse_vary("ib.kernel=\"peskin4\",\"cosine4\"").is_ok());
    }

    #[test]
    fn splits_values_outside_brackets_and_quotes() {
        assert_eq!(split_values("0.1, 0.2").unwrap(), ["0.1", "0.2"]);
        assert_eq!(
            split_values("[32, 128],[64,256]").unwrap(),
            ["[32, 128]", "[64,256]"]
        );
        assert_eq!(split_values("\"a,b\",c").unwrap(), ["\"a,b\"", "c"]);
        assert!(split_values("1,,2").is_err());
        assert!(split_values("1,").is_err());
        assert!(split_values("[1,2").is_err());
        assert!(split_values("\"a").is_err());
    }

    #[test]
    fn a_product_over_the_cap_is_refused_before_it_is_built() {
        let axis = |k: &str| {
            parse_vary(&format!(
                "{k}={}",
                (0..100)
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            ))
            .unwrap()
        };
        let axes = [axis("a.b"), axis("c.d"), axis("e.f")];
        let Err(err) = variants(&axes) else {
            panic!("10⁶ variants must be refused")
        };
        let err = err.message;
        assert!(
            err.contains("a.b (100) × c.d (100) × e.f (100) makes 1000000 variants"),
            "{err}"
        );
        assert_eq!(variants(&axes[..2]).unwrap().len(), MAX_VARIANTS);
    }

    #[test]
    fn names_are_safe_and_distinct() {
        let axes = vec![
            parse_vary("fluid.viscosity=0.1,0.2").unwrap(),
            parse_vary("domain.cells=[32, 128],[64,256]").unwrap(),
        ];
        let v = variants(&axes).unwrap();
        let names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "fluid.viscosity=0.1,domain.cells=32_128",
                "fluid.viscosity=0.1,domain.cells=64_256",
                "fluid.viscosity=0.2,domain.cells=32_128",
                "fluid.viscosity=0.2,domain.cells=64_256",
            ]
        );
        assert_eq!(
            v[1].overrides,
            ["fluid.viscosity=0.1", "domain.cells=[64,256]"]
        );
        assert_eq!(sanitise("../x y/é"), ".._xy__");
        let clash = vec![parse_vary("name=a/b,a_b").unwrap()];
        assert!(variants(&clash).is_err());
        assert!(parse_vary("fluid.viscosity=1,1").is_err());
        assert!(parse_vary("fluid..viscosity=1").is_err());
        assert!(parse_vary("fluid.viscosity").is_err());
    }
}
