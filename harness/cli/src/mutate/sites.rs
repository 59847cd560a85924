//! Single-site mutants of a Verilog source: where they are and what they
//! change ([`Mutant`], [`mutants_of`]).
//!
//! A mutant replaces one span of one file. The kinds:
//! - **operators**: `&&` <-> `||`, `==` <-> `!=`, `>=` -> `>`, `>` -> `>=`,
//!   a binary `+` <-> `-`, `&` <-> `|`, `^` -> `|`;
//! - **constants**: `1'b0` <-> `1'b1`, a sized decimal `N'dK` -> `N'd(K+1)`
//!   (and `K-1` for K > 0);
//! - **dropped conditions**: `if (c)` -> `if (1'b1)` and `if (1'b0)`;
//! - **stuck register bits**: a nonblocking `lhs <= rhs;` with bit 0 stuck
//!   at 1 (`(rhs) | 1'b1`) or at 0 (`((rhs) >> 1) << 1`).
//!
//! Only logic is mutated: comments, strings, `ifdef FORMAL` and `ifndef
//! SYNTHESIS` sections (properties and simulation checks), declarations
//! (`parameter`, `localparam`, ports, `wire`/`reg` widths) and anything
//! inside `[...]` (widths and indices) are left alone. Sites are listed in
//! file order, so a mutant's index names it for good as long as the file
//! does not change ([`Mutant::id`] carries the file's hash).

/// One mutant of one file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mutant {
    /// The file, relative to the repository root (`rtl/core/mac_pe.v`).
    pub file: String,
    /// 1-based line of the span's start.
    pub line: usize,
    /// The kind (`op`, `const`, `cond`, `stuck0`, `stuck1`).
    pub kind: &'static str,
    /// Byte span in the file.
    pub start: usize,
    /// Byte span end (exclusive).
    pub end: usize,
    /// The text that replaces the span.
    pub replacement: String,
}

impl Mutant {
    /// The file's text with this mutation.
    pub fn apply(&self, text: &str) -> String {
        format!(
            "{}{}{}",
            &text[..self.start],
            self.replacement,
            &text[self.end..]
        )
    }

    /// The original text of the span.
    pub fn original<'a>(&self, text: &'a str) -> &'a str {
        &text[self.start..self.end]
    }

    /// A one-line description: `file:line kind: original -> replacement`.
    pub fn describe(&self, text: &str) -> String {
        let squash = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
        format!(
            "{}:{} {}: `{}` -> `{}`",
            self.file,
            self.line,
            self.kind,
            squash(self.original(text)),
            squash(&self.replacement)
        )
    }
}

/// Which bytes of `text` are logic that may be mutated: not a comment, not
/// inside a FORMAL or simulation-only section, not a declaration line, not
/// inside brackets.
fn mutable_mask(text: &str) -> Vec<bool> {
    let b = text.as_bytes();
    let mut m = vec![true; b.len()];
    let mut i = 0;
    // comments and strings
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                m[i] = false;
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                m[i] = false;
                i += 1;
            }
            for _ in 0..2 {
                if i < b.len() {
                    m[i] = false;
                    i += 1;
                }
            }
        } else if b[i] == b'"' {
            m[i] = false;
            i += 1;
            while i < b.len() && b[i] != b'"' {
                m[i] = false;
                i += 1;
            }
            if i < b.len() {
                m[i] = false;
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    // line-level exclusions: FORMAL and simulation-only sections, and
    // declarations
    let mut pos = 0;
    let mut skip_depth = 0usize; // inside an excluded `ifdef section
    let mut depth = 0usize; // `ifdef nesting
    let mut skip_at: Vec<usize> = Vec::new();
    let mut in_header = true; // the module's parameter and port list
    for line in text.split_inclusive('\n') {
        let t = line.trim_start();
        let directive = t.starts_with('`');
        if t.starts_with("`ifdef") || t.starts_with("`ifndef") {
            depth += 1;
            let excluded = t.starts_with("`ifdef FORMAL") || t.starts_with("`ifndef SYNTHESIS");
            if excluded {
                skip_at.push(depth);
                skip_depth += 1;
            }
        } else if t.starts_with("`endif") {
            if skip_at.last() == Some(&depth) {
                skip_at.pop();
                skip_depth -= 1;
            }
            depth = depth.saturating_sub(1);
        }
        if t.starts_with("module ") {
            in_header = true;
        }
        let decl = [
            "parameter",
            "localparam",
            "input",
            "output",
            "inout",
            "integer",
            "genvar",
            "function",
            "endfunction",
            "module",
            "`",
        ]
        .iter()
        .any(|k| t.starts_with(k));
        // a net or variable declaration without an initializer, and loop
        // headers (a mutated bound or step would not elaborate or end)
        let plain_decl = (t.starts_with("wire") || t.starts_with("reg")) && !t.contains('=');
        let loop_head = t.starts_with("for ") || t.starts_with("for(");
        if skip_depth > 0 || directive || decl || plain_decl || loop_head || in_header {
            for x in &mut m[pos..pos + line.len()] {
                *x = false;
            }
        }
        if in_header && t.contains(");") {
            in_header = false;
        }
        pos += line.len();
    }
    // brackets
    let mut nest = 0usize;
    for (i, c) in b.iter().enumerate() {
        match c {
            b'[' if m[i] => {
                nest += 1;
                m[i] = false;
            }
            b']' if nest > 0 => {
                nest -= 1;
                m[i] = false;
            }
            _ if nest > 0 => m[i] = false,
            _ => {}
        }
    }
    m
}

/// An expression of literals only (`{21*32{1'b0}}`, `8'd0`): no name in
/// it. Its stuck bit is a constant mutant, or none at all.
fn is_constant(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_alphabetic() || c == b'_' || c == b'$' {
            // a name, unless it is a literal's base and digits (`'b0`, `'hFF`)
            let after_quote = i > 0 && b[i - 1] == b'\'';
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            if !after_quote && !is_literal(&s[start..i]) {
                return false;
            }
        } else {
            i += 1;
        }
    }
    true
}

/// A number: `12`, or a sized or based literal (`6'd21`, `1'b0`,
/// `8'hFF`).
fn is_literal(s: &str) -> bool {
    match s.split_once('\'') {
        None => !s.is_empty() && s.bytes().all(|c| c.is_ascii_digit()),
        Some((w, v)) => {
            w.bytes().all(|c| c.is_ascii_digit())
                && v.len() > 1
                && matches!(v.as_bytes()[0], b'b' | b'd' | b'h' | b'o' | b's')
                && v[1..]
                    .bytes()
                    .all(|c| c.is_ascii_alphanumeric() || c == b'_')
        }
    }
}

fn line_of(text: &str, at: usize) -> usize {
    text[..at].bytes().filter(|&c| c == b'\n').count() + 1
}

fn is_word(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c == b'\''
}

/// Every mutant of `text` (the file `file`), in file order.
pub fn mutants_of(file: &str, text: &str) -> Vec<Mutant> {
    let m = mutable_mask(text);
    let b = text.as_bytes();
    let ok = |i: usize, n: usize| i + n <= b.len() && m[i..i + n].iter().all(|&x| x);
    let mut out = Vec::new();
    let mut push = |start: usize, end: usize, kind: &'static str, rep: String| {
        out.push(Mutant {
            file: file.to_string(),
            line: line_of(text, start),
            kind,
            start,
            end,
            replacement: rep,
        });
    };
    let prev_nonspace = |i: usize| -> Option<u8> {
        b[..i]
            .iter()
            .rev()
            .find(|c| !c.is_ascii_whitespace())
            .copied()
    };
    let mut i = 0;
    while i < b.len() {
        if !m[i] {
            i += 1;
            continue;
        }
        let two = if i + 2 <= b.len() {
            &b[i..i + 2]
        } else {
            &b[i..]
        };
        let next = b.get(i + 1).copied().unwrap_or(b' ');
        let prev = if i > 0 { b[i - 1] } else { b' ' };
        match two {
            b"&&" if ok(i, 2) => {
                push(i, i + 2, "op", "||".into());
                i += 2;
                continue;
            }
            b"||" if ok(i, 2) => {
                push(i, i + 2, "op", "&&".into());
                i += 2;
                continue;
            }
            b"==" if ok(i, 2) && next == b'=' && b.get(i + 2) != Some(&b'=') => {
                push(i, i + 2, "op", "!=".into());
                i += 2;
                continue;
            }
            b"!=" if ok(i, 2) => {
                push(i, i + 2, "op", "==".into());
                i += 2;
                continue;
            }
            b">=" if ok(i, 2) && prev != b'>' => {
                push(i, i + 2, "op", ">".into());
                i += 2;
                continue;
            }
            _ => {}
        }
        let c = b[i];
        let binary = prev_nonspace(i).is_some_and(|p| is_word(p) || p == b')');
        match c {
            b'>' if next != b'>' && next != b'=' && prev != b'>' && prev != b'-' && binary => {
                push(i, i + 1, "op", ">=".into())
            }
            b'+' if next != b'+' && next != b':' && prev != b'+' && binary => {
                push(i, i + 1, "op", "-".into())
            }
            b'-' if next != b'-' && next != b':' && next != b'>' && prev != b'-' && binary => {
                push(i, i + 1, "op", "+".into())
            }
            b'&' if next != b'&' && prev != b'&' && binary => push(i, i + 1, "op", "|".into()),
            b'|' if next != b'|' && prev != b'|' && binary => push(i, i + 1, "op", "&".into()),
            b'^' if binary => push(i, i + 1, "op", "|".into()),
            _ => {}
        }
        // constants
        if text[i..].starts_with("1'b0") && ok(i, 4) && (i == 0 || !is_word(b[i - 1])) {
            push(i, i + 4, "const", "1'b1".into());
            i += 4;
            continue;
        }
        if text[i..].starts_with("1'b1") && ok(i, 4) && (i == 0 || !is_word(b[i - 1])) {
            push(i, i + 4, "const", "1'b0".into());
            i += 4;
            continue;
        }
        if c.is_ascii_digit() && (i == 0 || !is_word(b[i - 1])) {
            // N'dK
            let mut j = i;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            if text[j..].starts_with("'d") {
                let k0 = j + 2;
                let mut k = k0;
                while k < b.len() && b[k].is_ascii_digit() {
                    k += 1;
                }
                if k > k0 && ok(i, k - i) {
                    let width = &text[i..j];
                    if let Ok(v) = text[k0..k].parse::<u64>() {
                        push(i, k, "const", format!("{width}'d{}", v + 1));
                        if v > 0 {
                            push(i, k, "const", format!("{width}'d{}", v - 1));
                        }
                    }
                }
                i = k.max(i + 1);
                continue;
            }
            i = j;
            continue;
        }
        // if (cond)
        if text[i..].starts_with("if") && (i == 0 || !is_word(b[i - 1])) && ok(i, 2) {
            let mut j = i + 2;
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            if j < b.len() && b[j] == b'(' {
                let mut d = 0usize;
                let mut k = j;
                while k < b.len() {
                    match b[k] {
                        b'(' => d += 1,
                        b')' => {
                            d -= 1;
                            if d == 0 {
                                break;
                            }
                        }
                        _ => {}
                    }
                    k += 1;
                }
                if k < b.len() && ok(j, k + 1 - j) {
                    push(j, k + 1, "cond", "(1'b1)".into());
                    push(j, k + 1, "cond", "(1'b0)".into());
                }
            }
        }
        // lhs <= rhs;  (a nonblocking assignment: `<=` after an lvalue at
        // the start of a statement)
        if text[i..].starts_with("<=") && ok(i, 2) {
            let line_start = text[..i].rfind('\n').map_or(0, |p| p + 1);
            let lhs = text[line_start..i].trim();
            let is_stmt = !lhs.is_empty()
                && lhs.bytes().all(|c| {
                    is_word(c)
                        || c == b'['
                        || c == b']'
                        || c == b'{'
                        || c == b'}'
                        || c == b','
                        || c == b' '
                        || c == b'*'
                        || c == b':'
                        || c == b'+'
                        || c == b'.'
                });
            if is_stmt {
                if let Some(semi) = text[i..].find(';') {
                    let (rs, re) = (i + 2, i + semi);
                    let rhs = text[rs..re].trim();
                    // (a literal's stuck bit is a constant mutant, or none)
                    let literal = is_constant(rhs);
                    if !rhs.is_empty() && !literal && m[rs..re].iter().any(|&x| x) {
                        push(rs, re, "stuck1", format!(" ({rhs}) | 1'b1"));
                        push(rs, re, "stuck0", format!(" (({rhs}) >> 1) << 1"));
                    }
                }
            }
            i += 2;
            continue;
        }
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "\
// a + b in a comment
module m #(parameter integer W = 4 + 1) (input wire a, output reg q);
    wire [W-1:0] x;
    wire y = a && b;
    always @(posedge clk) begin
        if (a == 1'b0)
            q <= x + 6'd3;
    end
`ifdef FORMAL
    always @(*) assert(q || a);
`endif
endmodule
";

    #[test]
    fn literals_are_told_from_expressions() {
        assert!(is_literal("12") && is_literal("6'd21") && is_literal("8'hFF"));
        assert!(is_literal("1'b0"));
        assert!(!is_literal("x + 1") && !is_literal("S_INV") && !is_literal("{1'b0, a}"));
        assert!(is_constant("{21*32{1'b0}}") && is_constant("8'hFF") && is_constant("48'd0"));
        assert!(!is_constant("{1'b0, a}") && !is_constant("S_INV") && !is_constant("x + 8'd1"));
    }

    #[test]
    fn sites_are_logic_only() {
        let ms = mutants_of("m.v", SRC);
        let d: Vec<String> = ms.iter().map(|m| m.describe(SRC)).collect();
        // nothing from the comment, the header, the width or FORMAL
        assert!(
            d.iter().all(|s| !s.contains(":1 ") && !s.contains(":2 ")),
            "{d:#?}"
        );
        assert!(d.iter().all(|s| !s.contains(":10 ")), "{d:#?}");
        assert!(d.iter().any(|s| s == "m.v:4 op: `&&` -> `||`"), "{d:#?}");
        assert!(d.iter().any(|s| s == "m.v:6 op: `==` -> `!=`"), "{d:#?}");
        assert!(
            d.iter().any(|s| s == "m.v:6 const: `1'b0` -> `1'b1`"),
            "{d:#?}"
        );
        assert!(
            d.iter()
                .any(|s| s == "m.v:6 cond: `(a == 1'b0)` -> `(1'b1)`"),
            "{d:#?}"
        );
        assert!(d.iter().any(|s| s == "m.v:7 op: `+` -> `-`"), "{d:#?}");
        assert!(
            d.iter().any(|s| s == "m.v:7 const: `6'd3` -> `6'd4`"),
            "{d:#?}"
        );
        assert!(
            d.iter().any(|s| s == "m.v:7 const: `6'd3` -> `6'd2`"),
            "{d:#?}"
        );
        assert!(
            d.iter()
                .any(|s| s == "m.v:7 stuck1: `x + 6'd3` -> `(x + 6'd3) | 1'b1`"),
            "{d:#?}"
        );
        // applying a mutant changes exactly its span
        let m = ms.iter().find(|m| m.kind == "op" && m.line == 4).unwrap();
        let t = m.apply(SRC);
        assert!(t.contains("wire y = a || b;"));
        assert_eq!(t.len(), SRC.len());
    }

    /// Every module file under rtl/ is mutated, but the generated ROM and
    /// `mac_array.v` (instances and wiring only), so a new module cannot be
    /// left out of the campaign.
    #[test]
    fn every_module_file_is_in_the_default_list() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for dir in ["rtl/common", "rtl/core", "rtl/fp"] {
            for e in std::fs::read_dir(root.join(dir)).unwrap() {
                let name = e.unwrap().file_name().to_string_lossy().into_owned();
                if !name.ends_with(".v") || name == "fpe_rom.v" || name == "mac_array.v" {
                    continue;
                }
                let path = format!("{dir}/{name}");
                assert!(
                    super::super::DEFAULT_FILES.contains(&path.as_str()),
                    "{path} is not in mutate::DEFAULT_FILES"
                );
            }
        }
    }

    #[test]
    fn every_rtl_file_has_sites_and_they_are_stable() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for f in super::super::DEFAULT_FILES {
            let text = std::fs::read_to_string(root.join(f)).unwrap();
            let a = mutants_of(f, &text);
            assert!(!a.is_empty(), "{f}");
            assert_eq!(a, mutants_of(f, &text));
            for m in &a {
                assert!(m.start < m.end && m.end <= text.len(), "{m:?}");
            }
        }
    }
}
