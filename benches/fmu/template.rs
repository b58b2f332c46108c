//! The page's prose lives in a template with named placeholders, `{name}` (a lower-case
//! letter, then letters, digits and `_`); any other brace is text. Filling it fails on a
//! placeholder without a value and on a value without a placeholder, so code and prose
//! cannot drift apart silently.

use std::collections::BTreeMap;

/// The placeholder starting at `text[0] == '{'`, if there is one: its name and length.
fn placeholder(text: &str) -> Option<(&str, usize)> {
    let end = text.find('}')?;
    let name = &text[1..end];
    let mut chars = name.chars();
    let first = chars.next()?;
    (first.is_ascii_lowercase()
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'))
    .then_some((name, end + 1))
}

/// `template` with every placeholder replaced by its value in `values`.
pub fn fill(
    template_name: &str,
    template: &str,
    values: &BTreeMap<String, String>,
) -> Result<String, String> {
    let mut out =
        String::with_capacity(template.len() + values.values().map(String::len).sum::<usize>());
    let mut used = std::collections::BTreeSet::new();
    let mut missing = Vec::new();
    let mut rest = template;
    while let Some(start) = rest.find('{') {
        out.push_str(&rest[..start]);
        rest = &rest[start..];
        match placeholder(rest) {
            Some((name, len)) => {
                match values.get(name) {
                    Some(value) => out.push_str(value),
                    None => missing.push(name.to_string()),
                }
                used.insert(name);
                rest = &rest[len..];
            }
            None => {
                out.push('{');
                rest = &rest[1..];
            }
        }
    }
    out.push_str(rest);
    let unused: Vec<&str> = values
        .keys()
        .map(String::as_str)
        .filter(|k| !used.contains(k))
        .collect();
    if !missing.is_empty() || !unused.is_empty() {
        let mut problems = Vec::new();
        if !missing.is_empty() {
            problems.push(format!(
                "placeholders with no value: {}",
                missing.join(", ")
            ));
        }
        if !unused.is_empty() {
            problems.push(format!("values with no placeholder: {}", unused.join(", ")));
        }
        return Err(format!("{template_name}: {}", problems.join("; ")));
    }
    Ok(out)
}
