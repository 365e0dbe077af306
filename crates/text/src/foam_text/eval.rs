//! The arithmetic of `#eval`: numbers, `+ - * /`, parentheses, `pi()` and the usual scalar
//! functions (`sqrt`, `pow`, `sin`, `min`, `degToRad`, ...). Anything else (vectors,
//! fields, `^`) is refused with a message saying what is read. Every operation is checked
//! before it is done, so no input reaches a floating-point trap (the solver runs with
//! OpenFOAM's traps enabled).

/// Why an expression cannot be evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Why(pub String);

impl From<String> for Why {
    fn from(s: String) -> Self {
        Why(s)
    }
}

impl From<&str> for Why {
    fn from(s: &str) -> Self {
        Why(s.to_string())
    }
}

impl std::fmt::Display for Why {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// A value or why there is none.
type Step = std::result::Result<f64, Why>;

/// Evaluates `expr` (macros already replaced by their values) for the expression `shown`
/// at `line` of `path`; the error names them and says why it cannot.
pub fn eval(
    expr: &str,
    shown: &str,
    path: &std::path::Path,
    line: usize,
) -> crate::error::Result<f64> {
    eval_text(expr).map_err(|w| {
        super::syntax(
            path,
            line,
            format!("cannot evaluate `{}`: {w}", shown.trim()),
        )
    })
}

fn eval_text(expr: &str) -> Step {
    let mut p = Eval {
        s: expr.as_bytes(),
        pos: 0,
        depth: 0,
    };
    let v = p.sum()?;
    p.blank();
    if p.pos < p.s.len() {
        return Err(Why::from(format!(
            "unexpected `{}` in `{}` (#eval reads numbers, + - * /, parentheses and scalar \
             functions such as sqrt, pow, sin, min, pi())",
            &expr[p.pos..],
            expr.trim()
        )));
    }
    Ok(v)
}

/// The largest magnitude kept: beyond it an operation would overflow.
const BIG: f64 = 1e300;

fn finite(x: f64, what: &str) -> Step {
    if x.is_finite() && x.abs() <= BIG {
        Ok(x)
    } else {
        Err(Why::from(format!("{what} is out of range")))
    }
}

struct Eval<'a> {
    s: &'a [u8],
    pos: usize,
    depth: usize,
}

impl Eval<'_> {
    fn blank(&mut self) {
        while self.pos < self.s.len() && self.s[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
    }

    fn eat(&mut self, c: u8) -> bool {
        self.blank();
        if self.s.get(self.pos) == Some(&c) {
            self.pos += 1;
            true
        } else {
            false
        }
    }

    fn sum(&mut self) -> Step {
        let mut v = self.product()?;
        loop {
            if self.eat(b'+') {
                let r = self.product()?;
                v = finite(v + r, "a sum")?;
            } else if self.eat(b'-') {
                let r = self.product()?;
                v = finite(v - r, "a difference")?;
            } else {
                return Ok(v);
            }
        }
    }

    fn product(&mut self) -> Step {
        let mut v = self.unary()?;
        loop {
            if self.eat(b'*') {
                let r = self.unary()?;
                if v.abs() > 1.0 && r.abs() > BIG / v.abs() {
                    return Err(Why::from("a product is out of range"));
                }
                v *= r;
            } else if self.eat(b'/') {
                let r = self.unary()?;
                if r == 0.0 || (r.abs() < 1.0 && v.abs() > BIG * r.abs()) {
                    return Err(Why::from("a division by zero (or out of range)"));
                }
                v /= r;
            } else if self.eat(b'^') {
                return Err(Why::from(
                    "`^` is not an operator of #eval: write pow(a, b)",
                ));
            } else {
                return Ok(v);
            }
        }
    }

    fn unary(&mut self) -> Step {
        if self.eat(b'-') {
            return Ok(-self.unary()?);
        }
        if self.eat(b'+') {
            return self.unary();
        }
        self.primary()
    }

    fn primary(&mut self) -> Step {
        self.depth += 1;
        if self.depth > super::MAX_NESTING {
            return Err(Why::from("parentheses nested too deep"));
        }
        let r = self.primary_here();
        self.depth -= 1;
        r
    }

    fn primary_here(&mut self) -> Step {
        self.blank();
        if self.eat(b'(') {
            let v = self.sum()?;
            return if self.eat(b')') {
                Ok(v)
            } else {
                Err(Why::from("`(` without `)`"))
            };
        }
        let start = self.pos;
        let s = self.s;
        if s.get(self.pos)
            .is_some_and(|c| c.is_ascii_digit() || *c == b'.')
        {
            while self.pos < s.len() && (s[self.pos].is_ascii_alphanumeric() || s[self.pos] == b'.')
                || (self.pos > start
                    && matches!(s[self.pos - 1], b'e' | b'E')
                    && matches!(s.get(self.pos), Some(b'+' | b'-')))
            {
                self.pos += 1;
            }
            let w = String::from_utf8_lossy(&s[start..self.pos]);
            return w
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Why(format!("`{w}` is not a number")));
        }
        while self.pos < s.len() && (s[self.pos].is_ascii_alphanumeric() || s[self.pos] == b'_') {
            self.pos += 1;
        }
        let name = String::from_utf8_lossy(&s[start..self.pos]).into_owned();
        if name.is_empty() {
            return Err(Why::from(match s.get(self.pos) {
                Some(&c) => format!("unexpected `{}`", c as char),
                None => "an operand is missing at the end".into(),
            }));
        }
        if !self.eat(b'(') {
            return Err(Why::from(format!(
                "`{name}` is not a number (a `$macro` not defined, or a field name, which \
                 #eval does not read here)"
            )));
        }
        let mut args = Vec::new();
        if !self.eat(b')') {
            loop {
                args.push(self.sum()?);
                if self.eat(b')') {
                    break;
                }
                if !self.eat(b',') {
                    return Err(Why::from(format!(
                        "`,` or `)` expected in the arguments of `{name}`"
                    )));
                }
            }
        }
        call(&name, &args)
    }
}

/// The function `name` of `args`, domain checked.
fn call(name: &str, args: &[f64]) -> Step {
    let bad = || Err(Why::from(format!("`{name}` of {args:?} is not defined")));
    let one = |f: fn(f64) -> f64, ok: fn(f64) -> bool| match args {
        [x] if ok(*x) => finite(f(*x), name),
        _ => bad(),
    };
    let any = |_: f64| true;
    match name {
        "pi" if args.is_empty() => Ok(std::f64::consts::PI),
        "sqrt" => one(f64::sqrt, |x| x >= 0.0),
        "cbrt" => one(f64::cbrt, any),
        "exp" => one(f64::exp, |x| x < 690.0),
        "log" => one(f64::ln, |x| x > 0.0),
        "log10" => one(f64::log10, |x| x > 0.0),
        "sin" => one(f64::sin, |x| x.abs() < 1e15),
        "cos" => one(f64::cos, |x| x.abs() < 1e15),
        "tan" => one(f64::tan, |x| x.abs() < 1e15),
        "asin" => one(f64::asin, |x| x.abs() <= 1.0),
        "acos" => one(f64::acos, |x| x.abs() <= 1.0),
        "atan" => one(f64::atan, any),
        "sinh" | "cosh" => one(if name == "sinh" { f64::sinh } else { f64::cosh }, |x| {
            x.abs() < 690.0
        }),
        "tanh" => one(f64::tanh, any),
        "mag" | "abs" => one(f64::abs, any),
        "sign" => one(f64::signum, any),
        "floor" => one(f64::floor, any),
        "ceil" => one(f64::ceil, any),
        "round" => one(f64::round, any),
        "degToRad" => one(f64::to_radians, |x| x.abs() < 1e300),
        "radToDeg" => one(f64::to_degrees, |x| x.abs() < 1e298),
        "atan2" => match args {
            [y, x] if *x != 0.0 || *y != 0.0 => Ok(y.atan2(*x)),
            _ => bad(),
        },
        "min" if !args.is_empty() => Ok(args.iter().copied().fold(f64::INFINITY, f64::min)),
        "max" if !args.is_empty() => Ok(args.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
        "pow" => match args {
            [b, e] => pow(*b, *e).ok_or_else(|| Why(format!("pow({b}, {e}) is not defined"))),
            _ => bad(),
        },
        _ => Err(Why::from(format!(
            "unknown function `{name}` (#eval here reads scalar functions only)"
        ))),
    }
}

/// `b^e`, `None` if it is not a finite real number.
fn pow(b: f64, e: f64) -> Option<f64> {
    if b == 0.0 {
        return (e >= 0.0).then_some(if e == 0.0 { 1.0 } else { 0.0 });
    }
    if b < 0.0 && e.fract() != 0.0 {
        return None;
    }
    // the magnitude first, so that the power itself cannot overflow
    (e * b.abs().ln()).abs().lt(&690.0).then(|| b.powf(e))
}
