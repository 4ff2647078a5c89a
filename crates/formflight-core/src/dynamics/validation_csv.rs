//! Reading the stored reference tables under `validation/` in tests.

/// Numeric rows of `validation/<rel_path>` (comment lines `#` and the header skipped).
pub(crate) fn rows(rel_path: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/../../validation/{rel_path}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip_while(|l| l.starts_with('#'))
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

/// Rows of a two-column `name,value` table.
pub(crate) fn named_rows(rel_path: &str) -> Vec<(String, f64)> {
    let path = format!("{}/../../validation/{rel_path}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip_while(|l| l.starts_with('#'))
        .skip(1)
        .filter_map(|l| l.split_once(','))
        .map(|(a, b)| (a.to_string(), b.parse().unwrap()))
        .collect()
}
