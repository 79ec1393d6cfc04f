//! Writing CSV records (RFC 4180 quoting), shared by the tables of `sweep` and `compare`.

/// Appends one CSV line to `out`; fields with a comma, quote or line break are quoted.
pub fn push_record(out: &mut String, fields: impl Iterator<Item = String>) {
    let fields: Vec<String> = fields
        .map(|f| {
            if f.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", f.replace('"', "\"\""))
            } else {
                f
            }
        })
        .collect();
    out.push_str(&fields.join(","));
    out.push('\n');
}

#[cfg(test)]
mod tests {
    #[test]
    fn quotes_only_when_needed() {
        let mut s = String::new();
        super::push_record(
            &mut s,
            ["a".into(), "b,c".into(), "d\"e".into()].into_iter(),
        );
        assert_eq!(s, "a,\"b,c\",\"d\"\"e\"\n");
    }
}
