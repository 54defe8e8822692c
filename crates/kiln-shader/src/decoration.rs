//! naga_oil renames every item it takes from an imported module to
//! `{item}X_naga_oil_mod_X{BASE32(module)}X`, so that items of different modules cannot
//! clash in the composed module. Diagnostics and reflection show the names as written.

const PREFIX: &str = "X_naga_oil_mod_X";

/// An item name in the composed module, split into the module it came from (`None` for the
/// shader's own items) and its name in that module.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ItemName {
    pub module: Option<String>,
    pub name: String,
}

pub fn split_decorated(decorated: &str) -> ItemName {
    if let Some(at) = decorated.find(PREFIX) {
        let rest = &decorated[at + PREFIX.len()..];
        if let Some(encoded) = rest.strip_suffix('X')
            && let Some(module) = base32_decode(encoded)
        {
            return ItemName {
                module: Some(module),
                name: decorated[..at].to_string(),
            };
        }
    }
    ItemName {
        module: None,
        name: decorated.to_string(),
    }
}

/// Rewrite every decorated name in a message as `module::item`.
pub fn undecorate_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(PREFIX) {
        // The item name is the identifier run just before the prefix.
        let before = &rest[..at];
        let item_start = before
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |i| i + 1);
        let after = &rest[at + PREFIX.len()..];
        let encoded_len = after
            .find(|c: char| !(c.is_ascii_uppercase() || c.is_ascii_digit()))
            .unwrap_or(after.len());
        // The encoding ends with a closing `X`, which the uppercase run swallowed.
        let decoded = encoded_len
            .checked_sub(1)
            .filter(|&n| after.as_bytes().get(n) == Some(&b'X'))
            .and_then(|n| base32_decode(&after[..n]).map(|m| (m, n + 1)));
        match decoded {
            Some((module, used)) => {
                out.push_str(&before[..item_start]);
                out.push_str(&module);
                out.push_str("::");
                out.push_str(&before[item_start..]);
                rest = &after[used..];
            }
            None => {
                out.push_str(&rest[..at + PREFIX.len()]);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// RFC 4648 base32 without padding, the encoding naga_oil uses for module names.
fn base32_decode(text: &str) -> Option<String> {
    let mut bits: u64 = 0;
    let mut count = 0;
    let mut bytes = Vec::new();
    for c in text.bytes() {
        let value = match c {
            b'A'..=b'Z' => c - b'A',
            b'2'..=b'7' => c - b'2' + 26,
            _ => return None,
        };
        bits = (bits << 5) | u64::from(value);
        count += 5;
        if count >= 8 {
            count -= 8;
            bytes.push((bits >> count) as u8);
            bits &= (1 << count) - 1;
        }
    }
    String::from_utf8(bytes).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    // `common::tonemap` encoded the way naga_oil does it.
    const DECORATED: &str = "acesX_naga_oil_mod_XMNXW23LPNY5DU5DPNZSW2YLQX";

    #[test]
    fn splits_module_and_item() {
        assert_eq!(
            split_decorated(DECORATED),
            ItemName {
                module: Some("common::tonemap".into()),
                name: "aces".into()
            }
        );
        assert_eq!(split_decorated("hdr").module, None);
    }

    #[test]
    fn rewrites_names_inside_messages() {
        assert_eq!(
            undecorate_text(&format!("call to `{DECORATED}` is invalid")),
            "call to `common::tonemap::aces` is invalid"
        );
        assert_eq!(
            undecorate_text("nothing X_naga_oil_mod_X here"),
            "nothing X_naga_oil_mod_X here"
        );
    }
}
