use super::*;

fn texts(text: &str) -> Vec<Vec<String>> {
    commands(text)
        .into_iter()
        .map(|(_, w)| w.into_iter().map(|w| w.text).collect())
        .collect()
}

#[test]
fn continuations_join_as_input_cpp_does() {
    // the whitespace before `&` is kept, none is added, what follows `&` is dropped
    let text = "fix pts all particletemplate/sphere 1 &  \n  density constant 2500\nab&\ncd\n";
    let c = commands(text);
    assert_eq!(c.len(), 2);
    assert_eq!(
        c[0].0.text,
        "fix pts all particletemplate/sphere 1   density constant 2500"
    );
    assert_eq!((c[0].0.line, c[0].0.last_line), (1, 2));
    assert_eq!(c[0].1[7].text, "2500");
    assert_eq!(c[0].1[7].line, 2);
    assert_eq!(&text[c[0].1[7].span.clone()], "2500");
    assert!(!c[0].1[7].joined);
    assert_eq!(c[1].1.len(), 1);
    let ab = &c[1].1[0];
    assert_eq!((ab.text.as_str(), ab.line, ab.joined), ("abcd", 3, true));
    assert_eq!(&text[ab.span.clone()], "ab&\ncd");
    // a `&` ends a line only as its last non-blank character, also inside a comment or quotes
    assert_eq!(texts("a & b\n"), [["a", "&", "b"]]);
    assert_eq!(texts("a # note &\nb c\nd\n"), [vec!["a"], vec!["d"]]);
    assert_eq!(texts("print \"x &\ny\"\n"), [["print", "x y"]]);
    // a comment after `&` ends the continuation: the `&` is a word
    assert_eq!(texts("a & # c\nb\n"), [vec!["a", "&"], vec!["b"]]);
    // CR LF line ends
    assert_eq!(texts("a &\r\nb\r\nc\r\n"), [vec!["a", "b"], vec!["c"]]);
}

#[test]
fn the_end_of_the_file() {
    // without a final line break the last line is kept as read, `&` included
    assert_eq!(texts("a\nb &"), [vec!["a"], vec!["b", "&"]]);
    // a continuation pending at the end keeps its `&`
    assert_eq!(texts("a &\n"), [["a", "&"]]);
    assert_eq!(texts("a &\nb &\n"), [["a", "b", "&"]]);
    // ... unless the `&` is the logical line's first byte (3.8 reads the end of the file)
    assert_eq!(texts("a\n&\n"), [["a"]]);
    // blank lines are lines; the first line of a command is counted from 1
    let l = lines("\n\n  \nrun 1\n");
    assert_eq!(l.len(), 4);
    assert_eq!(l[3].line, 4);
    assert!(texts("").is_empty());
}

#[test]
fn comments_and_quotes() {
    let text = "print \"a # b\" 'c # d' # e\nvariable s string \"it's # x\" # y\n";
    let c = commands(text);
    assert_eq!(c[0].1.len(), 3);
    assert_eq!(c[0].1[1].text, "a # b");
    assert!(c[0].1[1].quoted);
    assert_eq!(&text[c[0].1[1].span.clone()], "a # b");
    assert_eq!(c[0].1[2].text, "c # d");
    // input.cpp's quote state: `'` inside `"..."` switches to `'`, and the closing `"` opens
    // a quote again, so the `#` after it starts no comment (3.8 reads `#` and `y` as words)
    assert_eq!(c[1].1[3].text, "it's # x");
    assert_eq!(c[1].0.code(), c[1].0.text);
    assert_eq!(c[1].1.len(), 6);
    // quote characters inside an unquoted word are kept; an empty quoted word is a word
    assert_eq!(texts("a b\"c \"\" d\n"), [["a", "b\"c", "", "d"]]);
    let e = &commands("x \"\"\n")[0].1[1];
    assert_eq!((e.span.clone(), e.quoted), (3..3, true));
    // what 3.8 stops on is given with the word
    let w = &commands("print \"abc\n")[0].1[1];
    assert_eq!(
        (w.text.as_str(), w.problem),
        ("abc", Some(QuoteProblem::Unbalanced))
    );
    let w = commands("print \"a\"b c\n");
    assert_eq!(w[0].1[1].problem, Some(QuoteProblem::NotFollowedBySpace));
    assert_eq!(w[0].1[1].text, "a");
    assert_eq!(w[0].1[2].text, "b");
    // no triple quotes in 3.8: `"""x"""` is an empty word LIGGGHTS refuses
    let w = &commands("print \"\"\"x\"\"\"\n")[0].1[1];
    assert_eq!(
        (w.text.as_str(), w.problem),
        ("", Some(QuoteProblem::NotFollowedBySpace))
    );
}

#[test]
fn spans_and_lines_of_non_ascii_text() {
    let text = "# \u{e9}t\u{e9}\nvariable d equal 0.001 # \u{b5}m &\n\nvariable e equal 2\n";
    let c = commands(text);
    // the `&` at the end of the comment continues it over the blank line
    assert_eq!(c.len(), 2);
    assert_eq!(c[0].0.last_line, 3);
    assert_eq!(&text[c[0].1[3].span.clone()], "0.001");
    assert_eq!(c[1].1[3].line, 4);
    assert_eq!(&text[c[1].1[3].span.clone()], "2");
}

/// Random scripts of the characters that matter (50 000 of up to 24 characters, a fixed
/// xorshift sequence): no panic, every word not [`Word::joined`] is its span of the original,
/// a joined one is its span less (some of) the `&` ... line breaks in it and starts and ends
/// where its span does, and every word's line is one of its logical line's.
#[test]
fn spans_hold_on_random_scripts() {
    let alphabet = [
        "a", " ", "&", "\n", "#", "\"", "'", "\u{e9}", "\r", "\t", "b", "\n",
    ];
    let joint = regex::Regex::new("&[ \t\r\x0b\x0c]*\n").unwrap();
    let mut x: u64 = 12345;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for _ in 0..50_000 {
        let n = next() % 24;
        let s: String = (0..n)
            .map(|_| alphabet[(next() % alphabet.len() as u64) as usize])
            .collect();
        for (l, words) in commands(&s) {
            assert!(l.line >= 1 && l.last_line >= l.line, "{s:?}");
            for w in words {
                let span = &s[w.span.clone()];
                if w.joined {
                    // the span less the dropped `&` ... line break of each joint
                    let mut rest = span.to_string();
                    while rest != w.text {
                        let Some(m) = joint.find(&rest) else { break };
                        rest.replace_range(m.range(), "");
                    }
                    assert_eq!(rest, w.text, "{s:?}");
                    assert!(span.starts_with(w.text.chars().next().unwrap()), "{s:?}");
                    assert!(span.ends_with(w.text.chars().last().unwrap()), "{s:?}");
                } else {
                    assert_eq!(span, w.text, "{s:?}");
                }
                assert!((l.line..=l.last_line).contains(&w.line), "{s:?}");
            }
        }
    }
}
