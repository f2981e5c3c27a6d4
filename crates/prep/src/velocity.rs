//! Initial velocities written as expressions of the position `x`, `y`, `z` (metres).
//!
//! Expressions are parsed by `evalexpr` 12, which already has `math::sin`, `math::cosh`, ...;
//! we also register the plain names (`sin`, `cos`, `tan`, `sinh`, `cosh`, `tanh`, `exp`, `ln`,
//! `sqrt`, `abs`) and the constant `pi`, so a mode shape reads as it is printed. evalexpr divides
//! integers as integers (`1/2` is 0); a scene author means real numbers, so every integer literal
//! is read as a float before parsing (`1/2` is 0.5).

use evalexpr::{
    build_operator_tree, ContextWithMutableFunctions, ContextWithMutableVariables,
    DefaultNumericTypes, Function, HashMapContext, Node, Value,
};

/// One compiled component expression.
pub struct Expr {
    tree: Node<DefaultNumericTypes>,
    text: String,
}

/// Rewrites integer literals as float literals: `2*x/3` becomes `2.0*x/3.0`. Digits inside an
/// identifier (`x2`) or after a decimal point or exponent are left alone.
pub fn floatify(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len() + 8);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let prev_ident =
            i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == '.');
        if c.is_ascii_digit() && !prev_ident {
            let start = i;
            let mut is_float = false;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i < chars.len() && chars[i] == '.' {
                is_float = true;
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    is_float = true;
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let lit: String = chars[start..i].iter().collect();
            out.push_str(&lit);
            if !is_float {
                out.push_str(".0");
            } else if lit.ends_with('.') {
                out.push('0');
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

impl Expr {
    /// Parses `text`; the error says what evalexpr did not understand.
    pub fn parse(text: &str) -> Result<Expr, String> {
        let tree = build_operator_tree::<DefaultNumericTypes>(&floatify(text))
            .map_err(|e| e.to_string())?;
        Ok(Expr {
            tree,
            text: text.to_string(),
        })
    }
    pub fn text(&self) -> &str {
        &self.text
    }
    /// Value at `p`; an error (unknown variable, non-number, NaN) says why.
    pub fn eval(&self, ev: &mut Evaluator, p: [f64; 3]) -> Result<f64, String> {
        for (name, v) in ["x", "y", "z"].iter().zip(p) {
            ev.ctx
                .set_value((*name).to_string(), Value::from_float(v))
                .map_err(|e| e.to_string())?;
        }
        let v = self
            .tree
            .eval_number_with_context(&ev.ctx)
            .map_err(|e| e.to_string())?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!(
                "evaluates to {v} at (x, y, z) = ({}, {}, {})",
                p[0], p[1], p[2]
            ))
        }
    }
}

/// The evaluation context: math functions and the position variables.
pub struct Evaluator {
    ctx: HashMapContext<DefaultNumericTypes>,
}

impl Default for Evaluator {
    fn default() -> Self {
        Self::new()
    }
}

impl Evaluator {
    pub fn new() -> Self {
        let mut ctx = HashMapContext::<DefaultNumericTypes>::new();
        type Unary = (&'static str, fn(f64) -> f64);
        let unary: [Unary; 10] = [
            ("sin", f64::sin),
            ("cos", f64::cos),
            ("tan", f64::tan),
            ("sinh", f64::sinh),
            ("cosh", f64::cosh),
            ("tanh", f64::tanh),
            ("exp", f64::exp),
            ("ln", f64::ln),
            ("sqrt", f64::sqrt),
            ("abs", f64::abs),
        ];
        for (name, f) in unary {
            ctx.set_function(
                name.to_string(),
                Function::new(move |a: &Value| Ok(Value::from_float(f(a.as_number()?)))),
            )
            .expect("a HashMapContext accepts functions");
        }
        ctx.set_value("pi".to_string(), Value::from_float(std::f64::consts::PI))
            .expect("a HashMapContext accepts values");
        Self { ctx }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(text: &str, p: [f64; 3]) -> f64 {
        Expr::parse(text)
            .unwrap()
            .eval(&mut Evaluator::new(), p)
            .unwrap()
    }

    #[test]
    fn hyperbolic_and_trig_functions_match_std() {
        let x = 0.37;
        assert_eq!(at("sinh(x)", [x, 0.0, 0.0]), x.sinh());
        assert_eq!(at("cosh(x)", [x, 0.0, 0.0]), x.cosh());
        assert_eq!(
            at("math::sinh(x) + math::cosh(y)", [x, 0.2, 0.0]),
            x.sinh() + 0.2f64.cosh()
        );
        assert_eq!(at("sin(x)*cos(z)", [x, 0.0, 1.5]), x.sin() * 1.5f64.cos());
        assert_eq!(
            at("sqrt(2e6/(3*(1-2*0.3975)*1000))", [0.0; 3]),
            (2e6f64 / (3.0 * (1.0 - 2.0 * 0.3975) * 1000.0)).sqrt()
        );
        assert!((at("pi", [0.0; 3]) - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn integer_literals_divide_as_reals() {
        assert_eq!(at("1/2", [0.0; 3]), 0.5);
        assert_eq!(at("3/2*x", [2.0, 0.0, 0.0]), 3.0);
        assert_eq!(at("x^2", [3.0, 0.0, 0.0]), 9.0);
        assert_eq!(at("if(x > 0, 1, -1)", [-0.5, 0.0, 0.0]), -1.0);
        assert_eq!(floatify("x2+1"), "x2+1.0");
        assert_eq!(
            floatify("2*x + 1.5e-3 - 3e2 + 4."),
            "2.0*x + 1.5e-3 - 3e2 + 4.0"
        );
    }

    #[test]
    fn bad_expressions_are_errors_not_panics() {
        let eval =
            |t: &str| Expr::parse(t).and_then(|e| e.eval(&mut Evaluator::new(), [0.1, 0.2, 0.3]));
        assert!(Expr::parse("sin(").is_err());
        assert!(eval("foo(x)").is_err(), "unknown function");
        assert!(eval("w + 1").is_err(), "unknown variable");
        assert!(eval("\"text\"").is_err(), "not a number");
        assert!(eval("ln(x - 5)").is_err(), "NaN is caught");
    }
}
