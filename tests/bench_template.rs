//! The placeholders of the benchmark's page template (`benches/fmu/template.rs`): a value for
//! each, a placeholder for each value, and every other brace left as text.

#[path = "../benches/fmu/template.rs"]
mod template;

use std::collections::BTreeMap;

fn values(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

#[test]
fn fills_every_placeholder_and_leaves_other_braces() {
    let page = template::fill(
        "t",
        "{steps} steps, {steps} again; {x_2}. Not placeholders: {} {A} {2x} {a-b} { and }",
        &values(&[("steps", "100 000"), ("x_2", "two")]),
    )
    .unwrap();
    assert_eq!(
        page,
        "100 000 steps, 100 000 again; two. Not placeholders: {} {A} {2x} {a-b} { and }"
    );
}

#[test]
fn a_placeholder_without_a_value_fails_and_is_named() {
    let error =
        template::fill("page.md.in", "{a} and {b} and {c}", &values(&[("a", "1")])).unwrap_err();
    assert!(error.starts_with("page.md.in:"), "{error}");
    assert!(error.contains("no value: b, c"), "{error}");
}

#[test]
fn a_value_without_a_placeholder_fails_and_is_named() {
    let error =
        template::fill("page.md.in", "{a}", &values(&[("a", "1"), ("stale", "2")])).unwrap_err();
    assert!(error.contains("no placeholder: stale"), "{error}");
}
