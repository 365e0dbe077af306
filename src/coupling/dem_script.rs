//! A LIGGGHTS input script read as LIGGGHTS reads it, for the checks made before the script
//! is handed over: its logical lines and words from the one tokenizer,
//! [`cfdem_text::liggghts_script`] (`&` continuations, `#` comments outside quotes, quoted
//! words, as LIGGGHTS 3.8's src/input.cpp), and the variables of
//! `variable NAME equal|string|index VALUE` substituted as `${NAME}` and `$X` (one-letter
//! names) in the lines after their definition. `equal` variables holding a formula are
//! substituted as their text (the checks that need a number parse it and skip what is not a
//! number). At most [`MAX_SUBSTITUTED`] bytes of values are substituted in a script; past
//! that, `${NAME}` and `$X` are left as they are.

use cfdem_text::liggghts_script;
use std::collections::HashMap;
use std::path::Path;

/// Bytes of variable values substituted in one script, at most: hundreds of times what a
/// real script substitutes, and a bound on a variable that doubles itself line by line
/// (`variable a string ${a}${a}`), whose text would outgrow the memory within 40 lines.
pub const MAX_SUBSTITUTED: usize = 1 << 16;

/// One command of the script: its words and the line it starts on (1-based).
#[derive(Debug, Clone, PartialEq)]
pub struct Command {
    /// The words after substitution; the first is the command's name.
    pub words: Vec<String>,
    /// The line of the script where the command starts.
    pub line: usize,
}

impl Command {
    /// The word after `key` (`... key value ...`), if any.
    pub fn after(&self, key: &str) -> Option<&str> {
        let i = self.words.iter().position(|w| w == key)?;
        self.words.get(i + 1).map(String::as_str)
    }

    /// The word after `key` as a number.
    pub fn number_after(&self, key: &str) -> Option<f64> {
        self.after(key).and_then(|w| w.parse().ok())
    }
}

/// The commands of `text`.
pub fn parse(text: &str) -> Vec<Command> {
    let mut vars: HashMap<String, String> = HashMap::new();
    let mut out = Vec::new();
    let mut budget = MAX_SUBSTITUTED;
    for line in liggghts_script::lines(text) {
        // LIGGGHTS substitutes on the line without its comment, then splits it into words
        let full = substitute(line.code(), &vars, &mut budget);
        let words: Vec<String> = liggghts_script::split(&full)
            .into_iter()
            .map(|p| full[p.range].to_string())
            .collect();
        if words.is_empty() {
            continue;
        }
        if words[0] == "variable" && words.len() >= 4 {
            // LIGGGHTS: `index` keeps its first definition, `equal` and `string` are replaced
            let value = words[3..].join(" ");
            match words[2].as_str() {
                "index" => {
                    vars.entry(words[1].clone()).or_insert(value);
                }
                "equal" | "string" => {
                    vars.insert(words[1].clone(), value);
                }
                _ => {}
            }
        }
        out.push(Command {
            words,
            line: line.line,
        });
    }
    out
}

/// The commands of the script at `path`.
pub fn read(path: &Path) -> std::io::Result<Vec<Command>> {
    Ok(parse(&std::fs::read_to_string(path)?))
}

/// `${NAME}` and `$X` replaced by the variables' values (unknown ones, and those longer than
/// what is left of `budget`, are left as they are).
fn substitute(line: &str, vars: &HashMap<String, String>, budget: &mut usize) -> String {
    let mut value = |name: &str| {
        let v = vars.get(name).filter(|v| v.len() <= *budget)?;
        *budget -= v.len();
        Some(v)
    };
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(i) = rest.find('$') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        if let Some(body) = after.strip_prefix('{') {
            if let Some(end) = body.find('}') {
                match value(&body[..end]) {
                    Some(v) => out.push_str(v),
                    None => out.push_str(&rest[i..i + end + 3]),
                }
                rest = &body[end + 1..];
                continue;
            }
        } else if let Some(c) = after.chars().next() {
            if let Some(v) = value(&c.to_string()) {
                out.push_str(v);
                rest = &after[c.len_utf8()..];
                continue;
            }
        }
        out.push('$');
        rest = after;
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::parse;

    #[test]
    fn comments_continuations_and_variables() {
        let text = "variable rhop equal 2500   # density\n\
                    variable d string 0.002\n\
                    variable x index 7\n\
                    fix pts all particletemplate/sphere 1 atom_type 1 &\n\
                    \x20   density constant ${rhop} radius constant ${d} # the grain\n\
                    print \"a # not a comment\"\n\
                    set atom 1 diameter $x density ${unknown}\n";
        let c = parse(text);
        assert_eq!(c.len(), 6);
        assert_eq!(c[3].line, 4);
        assert_eq!(c[3].words[3], "particletemplate/sphere");
        assert_eq!(c[3].number_after("constant"), Some(2500.0));
        assert_eq!(c[3].after("radius"), Some("constant"));
        assert_eq!(c[3].words.last().map(String::as_str), Some("0.002"));
        assert_eq!(c[4].words, ["print", "a # not a comment"]);
        assert_eq!(c[5].number_after("diameter"), Some(7.0));
        assert_eq!(c[5].after("density"), Some("${unknown}"));
        assert_eq!(c[5].line, 7);
    }

    /// fuzz/regressions/dem_script/doubling-variable: a variable doubled on each line grew
    /// to 2^40 times its size (out of memory).
    #[test]
    fn substitution_is_bounded() {
        let text = "variable a string xx\n".to_string()
            + &"variable a string ${a}${a}\n".repeat(40)
            + "print $a";
        let c = parse(&text);
        let total: usize = c.iter().flat_map(|c| &c.words).map(String::len).sum();
        assert!(total < 2 * super::MAX_SUBSTITUTED + text.len(), "{total}");
        assert_eq!(c.last().unwrap().words, ["print", "$a"]);
        assert_eq!(c[1].words[3], "xxxx");
    }

    /// `&` continuations are joined as LIGGGHTS 3.8 joins them (nothing added between the
    /// lines; a comment ending in `&` continues over the next line), and each command keeps
    /// the line it starts on, for the errors that name it.
    #[test]
    fn continued_commands_keep_their_first_line() {
        let text = "variable d equal 0.0&\n01\n\
                    fix pts all particletemplate/sphere 15485863 &\n\
                    \x20 atom_type 1 # the type &\n\
                    \x20 radius constant ${d}\n\
                    frobnicate ${d}\n";
        let c = parse(text);
        assert_eq!(c.len(), 3);
        assert_eq!((c[0].line, c[0].words[3].as_str()), (1, "0.001"));
        assert_eq!(c[1].line, 3);
        assert_eq!(c[1].words.last().map(String::as_str), Some("1"));
        assert_eq!(c[1].after("radius"), None);
        assert_eq!(c[2].line, 6);
        assert_eq!(c[2].words, ["frobnicate", "0.001"]);
    }
}
