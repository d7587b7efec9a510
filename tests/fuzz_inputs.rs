//! Property tests: random mutations of the shipped URDF and scenario never panic; each gives
//! either a model/scenario or a clear one-line error.
use erector::model::RobotModel;
use proptest::prelude::*;

const URDF: &str = include_str!("../models/erector.urdf");
const PAPER: &str = include_str!("../scenarios/paper.toml");

/// Replaces the `k`-th number in `text` by `v` (formatted as given).
fn replace_number(text: &str, k: usize, v: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut count = 0;
    let mut chars = text.char_indices().peekable();
    let bytes = text.as_bytes();
    let mut last = 0;
    while let Some((i, c)) = chars.next() {
        let starts = (c.is_ascii_digit() || c == '-')
            && (i == 0 || !(bytes[i - 1] as char).is_ascii_alphanumeric() && bytes[i - 1] != b'_');
        if starts {
            let mut j = i + 1;
            while j < bytes.len() && (bytes[j].is_ascii_digit() || b".eE-+".contains(&bytes[j])) {
                j += 1;
            }
            if count == k {
                out.push_str(&text[last..i]);
                out.push_str(v);
                out.push_str(&text[j..]);
                return out;
            }
            count += 1;
            while chars.peek().is_some_and(|(x, _)| *x < j) {
                chars.next();
            }
        }
        let _ = last;
        last = last.max(0);
    }
    text.to_string()
}

fn values() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0".to_string()),
        Just("-1".to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("1e308".to_string()),
        Just("-1e-300".to_string()),
        Just("".to_string()),
        Just("x".to_string()),
        (-1e4f64..1e4).prop_map(|v| format!("{v}")),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    #[test]
    fn mutated_urdf_never_panics(k in 0usize..400, v in values(), cut in 0usize..URDF.len(), mode in 0u8..3) {
        let text = match mode {
            0 => replace_number(URDF, k, &v),
            1 => URDF[..cut].to_string(),          // truncated file
            _ => { let mut s = URDF.to_string(); s.insert_str(cut.min(s.len()), &v); s } // garbage inserted
        };
        let r = std::panic::catch_unwind(|| erector::model::parse_urdf(&text).and_then(|r| RobotModel::from_urdf(&r)));
        prop_assert!(r.is_ok(), "panicked");
        if let Err(e) = r.unwrap() {
            let msg = e.to_string();
            prop_assert!(!msg.is_empty() && !msg.contains('\n'), "not one line: {msg:?}");
        }
    }

    #[test]
    fn mutated_scenario_never_panics(k in 0usize..80, v in values()) {
        let text = replace_number(PAPER, k, &v);
        let path = std::path::Path::new("scenarios/paper.toml");
        let r = std::panic::catch_unwind(|| {
            match erector::scenario::parse_scenario(&text, path) {
                Ok(sc) => {
                    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/models/erector.urdf");
                    erector::sim::build(&sc, urdf.as_ref()).map(|_| ()).map_err(|e| e.to_string())
                }
                Err(e) => Err(e.to_string()),
            }
        });
        prop_assert!(r.is_ok(), "panicked on {text:?}");
        if let Err(msg) = r.unwrap() {
            prop_assert!(!msg.contains('\n'), "not one line: {msg:?}");
        }
    }
}
