//! How memory budgets are written, in graph files (`budgets: {"3840x2160": "512MiB"}`) and
//! on the command line (`--budget 256MiB --size 3840x2160`): byte strings and output sizes.
//! Both come from untrusted text, so every malformed form is an error message, never a
//! panic or a silent wrap.

/// The largest budget accepted: 1 TiB, more memory than any GPU has. A larger figure is a
/// typo (a unit too large, a digit too many), not a budget.
pub const MAX_BUDGET_BYTES: u64 = 1 << 40;

/// The units a byte string takes, all binary. `KB`, `MB` and `GB` are refused: read as
/// 10^3 or 2^10 by different tools, they would make a budget ambiguous.
const UNITS: [(&str, u64); 4] = [
    ("B", 1),
    ("KiB", 1 << 10),
    ("MiB", 1 << 20),
    ("GiB", 1 << 30),
];

/// A byte string: a whole number, optional spaces, then `B`, `KiB`, `MiB` or `GiB`
/// (`256MiB`, `64 KiB`, `1048576B`); more than zero and at most [`MAX_BUDGET_BYTES`].
pub fn parse_bytes(text: &str) -> Result<u64, String> {
    let t = text.trim();
    if t.starts_with('-') {
        return Err(format!(
            "budget `{t}` is negative; a budget is more than 0 bytes"
        ));
    }
    let digits_end = t.find(|c: char| !c.is_ascii_digit()).unwrap_or(t.len());
    let (number, unit) = (&t[..digits_end], t[digits_end..].trim_start());
    if number.is_empty() {
        return Err(format!(
            "`{t}` is not a byte size: expected a whole number and a unit, e.g. `256MiB`"
        ));
    }
    if unit.starts_with(['.', ',']) {
        return Err(format!(
            "`{t}`: write a whole number of a smaller unit (`1536MiB`, not `1.5GiB`)"
        ));
    }
    let Some(&(_, scale)) = UNITS.iter().find(|(name, _)| *name == unit) else {
        return Err(unknown_unit(t, unit));
    };
    let bytes = number
        .parse::<u64>()
        .ok()
        .and_then(|n| n.checked_mul(scale))
        .filter(|&b| b <= MAX_BUDGET_BYTES)
        .ok_or_else(|| format!("budget `{t}` is more than 1 TiB, more than any GPU has"))?;
    if bytes == 0 {
        return Err(format!(
            "budget `{t}` is zero; a budget is more than 0 bytes"
        ));
    }
    Ok(bytes)
}

fn unknown_unit(text: &str, unit: &str) -> String {
    let decimal = ["KB", "kB", "MB", "GB", "TB", "K", "M", "G"];
    if unit.is_empty() {
        format!("`{text}` has no unit: write `{text}B`, `{text}KiB`, `{text}MiB` or `{text}GiB`")
    } else if decimal.contains(&unit) {
        let binary = match unit.chars().next() {
            Some('K' | 'k') => "KiB",
            Some('M') => "MiB",
            Some('G') => "GiB",
            _ => "GiB",
        };
        format!(
            "unit `{unit}` in `{text}` is ambiguous (powers of 10 or of 2); budgets use binary \
             units: write `{binary}`"
        )
    } else {
        format!("unknown unit `{unit}` in `{text}`: expected `B`, `KiB`, `MiB` or `GiB`")
    }
}

/// An output size `WIDTHxHEIGHT` (`x` or `X`), each 1 to 65536, as `kiln compile --size`
/// takes it.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let t = text.trim();
    let (w, h) = t
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{t}` is not a size: expected WIDTHxHEIGHT, e.g. 3840x2160"))?;
    let dimension = |s: &str, what: &str| -> Result<u32, String> {
        let n: u32 = s
            .trim()
            .parse()
            .map_err(|_| format!("bad {what} `{s}` in size `{t}`: expected a whole number"))?;
        if n == 0 || n > 65536 {
            return Err(format!(
                "{what} {n} in size `{t}` is out of range: width and height are 1 to 65536"
            ));
        }
        Ok(n)
    };
    Ok((dimension(w, "width")?, dimension(h, "height")?))
}

/// Bytes for messages: `268,435,456 bytes (256.0 MiB)`.
pub fn describe_bytes(bytes: u64) -> String {
    let unit = if bytes == 1 { "byte" } else { "bytes" };
    format!("{} {unit} ({})", grouped(bytes), short_bytes(bytes))
}

/// Bytes in the largest binary unit that keeps the figure at 1 or more: `31.6 MiB`.
pub fn short_bytes(bytes: u64) -> String {
    let (name, scale) = UNITS
        .iter()
        .rev()
        .find(|(_, scale)| bytes >= *scale)
        .copied()
        .unwrap_or(UNITS[0]);
    if scale == 1 {
        format!("{bytes} B")
    } else {
        format!("{:.1} {name}", bytes as f64 / scale as f64)
    }
}

/// Digits in groups of three: `1,048,576`.
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_strings_in_every_unit() {
        assert_eq!(parse_bytes("256MiB"), Ok(256 << 20));
        assert_eq!(parse_bytes(" 64 KiB "), Ok(64 << 10));
        assert_eq!(parse_bytes("1048576B"), Ok(1 << 20));
        assert_eq!(parse_bytes("2GiB"), Ok(2 << 30));
        assert_eq!(parse_bytes("1024GiB"), Ok(MAX_BUDGET_BYTES));
    }

    #[test]
    fn malformed_byte_strings_are_refused_with_a_reason() {
        for (text, says) in [
            ("12XB", "unknown unit `XB`"),
            ("0MiB", "zero"),
            ("-5MiB", "negative"),
            ("9999999999999GiB", "more than 1 TiB"),
            ("99999999999999999999999B", "more than 1 TiB"),
            ("1025GiB", "more than 1 TiB"),
            ("256MB", "ambiguous"),
            ("256", "no unit"),
            ("1.5GiB", "whole number"),
            ("MiB", "not a byte size"),
            ("", "not a byte size"),
            ("+5MiB", "not a byte size"),
        ] {
            let e = parse_bytes(text).expect_err(text);
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn sizes_and_their_limits() {
        assert_eq!(parse_size("3840x2160"), Ok((3840, 2160)));
        assert_eq!(parse_size("1X1"), Ok((1, 1)));
        assert_eq!(parse_size("65536x65536"), Ok((65536, 65536)));
        for (text, says) in [
            ("0x10", "width 0"),
            ("10x0", "height 0"),
            ("axb", "bad width `a`"),
            ("65537x10", "out of range"),
            ("3840", "not a size"),
            ("-1x5", "bad width"),
            ("99999999999x5", "bad width"),
        ] {
            let e = parse_size(text).expect_err(text);
            assert!(e.contains(says), "{text}: {e}");
        }
    }

    #[test]
    fn figures_read_back() {
        assert_eq!(grouped(0), "0");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(1_000), "1,000");
        assert_eq!(grouped(268_435_456), "268,435,456");
        assert_eq!(short_bytes(512), "512 B");
        assert_eq!(short_bytes(256 << 20), "256.0 MiB");
        assert_eq!(describe_bytes(3 << 29), "1,610,612,736 bytes (1.5 GiB)");
    }
}
