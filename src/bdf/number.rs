//! Nastran numbers: integers and reals as Nastran writes them.
//!
//! Reals: `1.5`, `1.`, `.5`, `-1.5E+3`, `1.5D-3`, `1.5-3` (exponent sign without a
//! letter), `1+5`, `1E5`. A real must have a decimal point or an exponent; a bare `10`
//! is an integer (Nastran rejects it in a real field, and so does seaload).

use nom::branch::alt;
use nom::bytes::complete::tag;
use nom::character::complete::{digit0, digit1, one_of};
use nom::combinator::{all_consuming, opt, recognize};
use nom::sequence::pair;
use nom::{IResult, Parser};

/// What a field's text is, as a number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Number {
    /// An integer.
    Int(i64),
    /// A real.
    Real(f64),
}

fn sign(i: &[u8]) -> IResult<&[u8], char> {
    one_of("+-").parse(i)
}

fn mantissa(i: &[u8]) -> IResult<&[u8], &[u8]> {
    recognize(pair(
        opt(sign),
        alt((
            recognize((digit1, tag("."), digit0)),
            recognize((tag("."), digit1)),
            digit1,
        )),
    ))
    .parse(i)
}

/// The exponent part: `E+3`, `D-3`, `E3`, or a bare sign `-3`.
fn exponent(i: &[u8]) -> IResult<&[u8], (Option<char>, &[u8])> {
    alt((
        (one_of("EeDd"), opt(sign), digit1).map(|(_, s, d)| (s, d)),
        (sign, digit1).map(|(s, d)| (Some(s), d)),
    ))
    .parse(i)
}

/// Parses a trimmed, non-empty field as a Nastran number. `None` if it is not one.
#[inline]
pub fn parse_number(text: &[u8]) -> Option<Number> {
    match fast_number(text) {
        Fast::Done(n) => Some(n),
        Fast::NotANumber => None,
        Fast::Slow => parse_number_exact(text),
    }
}

enum Fast {
    Done(Number),
    NotANumber,
    Slow,
}

/// A plain unsigned integer of at most 9 digits (the common id field), or `None`.
#[inline]
pub fn small_unsigned(t: &[u8]) -> Option<u32> {
    if t.is_empty() || t.len() > 9 {
        return None;
    }
    let mut v: u32 = 0;
    for &c in t {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            return None;
        }
        v = v * 10 + d as u32;
    }
    Some(v)
}

/// Powers of ten that are exact doubles.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The common case in one pass: at most 15 significant digits and a decimal exponent
/// of at most 22 in magnitude, where `digits × 10^e` (or `/ 10^−e`) is one correctly
/// rounded operation on exact operands (Clinger's fast path). Anything else goes to
/// [`parse_number_exact`].
#[inline]
fn fast_number(t: &[u8]) -> Fast {
    let mut i = 0;
    let neg = match t.first() {
        Some(b'-') => {
            i = 1;
            true
        }
        Some(b'+') => {
            i = 1;
            false
        }
        Some(_) => false,
        None => return Fast::NotANumber,
    };
    let mut mant: u64 = 0;
    let mut ndigits = 0u32;
    let mut frac_digits = 0i32;
    let mut any_digit = false;
    let mut point = false;
    while i < t.len() {
        let c = t[i];
        if c.is_ascii_digit() {
            any_digit = true;
            if mant == 0 && c == b'0' {
                if point {
                    frac_digits += 1;
                }
            } else {
                if ndigits >= 15 {
                    return Fast::Slow;
                }
                mant = mant * 10 + (c - b'0') as u64;
                ndigits += 1;
                if point {
                    frac_digits += 1;
                }
            }
        } else if c == b'.' && !point {
            point = true;
        } else {
            break;
        }
        i += 1;
    }
    if !any_digit {
        return Fast::NotANumber;
    }
    let mut exp: i32 = 0;
    let has_exp = i < t.len();
    if has_exp {
        let c = t[i];
        let mut j = i;
        if matches!(c, b'E' | b'e' | b'D' | b'd') {
            j += 1;
        } else if c != b'+' && c != b'-' {
            return Fast::NotANumber;
        }
        let eneg = match t.get(j) {
            Some(b'-') => {
                j += 1;
                true
            }
            Some(b'+') => {
                j += 1;
                false
            }
            _ => false,
        };
        if j >= t.len() {
            return Fast::NotANumber;
        }
        let mut e: i32 = 0;
        while j < t.len() {
            let c = t[j];
            if !c.is_ascii_digit() {
                return Fast::NotANumber;
            }
            if e > 10_000 {
                return Fast::Slow;
            }
            e = e * 10 + (c - b'0') as i32;
            j += 1;
        }
        exp = if eneg { -e } else { e };
    }
    if !point && !has_exp {
        // an integer
        return if ndigits <= 15 {
            let v = mant as i64;
            Fast::Done(Number::Int(if neg { -v } else { v }))
        } else {
            Fast::Slow
        };
    }
    let e10 = exp - frac_digits;
    let m = mant as f64;
    let v = if mant == 0 {
        0.0
    } else if (0..=22).contains(&e10) {
        m * POW10[e10 as usize]
    } else if (-22..0).contains(&e10) {
        m / POW10[(-e10) as usize]
    } else {
        return Fast::Slow;
    };
    Fast::Done(Number::Real(if neg { -v } else { v }))
}

/// The grammar in nom, and the correctly rounded standard parser for the value.
fn parse_number_exact(text: &[u8]) -> Option<Number> {
    let (_, (m, e)) = all_consuming((mantissa, opt(exponent))).parse(text).ok()?;
    let has_point = m.contains(&b'.');
    if !has_point && e.is_none() {
        // an integer
        let s = std::str::from_utf8(m).ok()?;
        return s.parse::<i64>().ok().map(Number::Int);
    }
    // Normalised text for the correctly rounded std parser: mantissa [e sign digits].
    let mut buf = [0u8; 64];
    let mut n = 0;
    let mut push = |b: &[u8], n: &mut usize| -> Option<()> {
        let end = *n + b.len();
        buf.get_mut(*n..end)?.copy_from_slice(b);
        *n = end;
        Some(())
    };
    push(m, &mut n)?;
    if let Some((s, d)) = e {
        push(b"e", &mut n)?;
        if let Some(s) = s {
            push(&[s as u8], &mut n)?;
        }
        push(d, &mut n)?;
    }
    let s = std::str::from_utf8(&buf[..n]).ok()?;
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .map(Number::Real)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn real(s: &str) -> f64 {
        match parse_number(s.as_bytes()) {
            Some(Number::Real(v)) => v,
            other => panic!("{s}: {other:?}"),
        }
    }

    #[test]
    fn nastran_reals() {
        assert_eq!(real("1.-3"), 1e-3);
        assert_eq!(real(".5"), 0.5);
        assert_eq!(real("7."), 7.0);
        assert_eq!(real("1+5"), 1e5);
        assert_eq!(real("1.0D+01"), 10.0);
        assert_eq!(real("-2.5e2"), -250.0);
        assert_eq!(real("+.25E-1"), 0.025);
        assert_eq!(real("1.5-3"), 1.5e-3);
        assert_eq!(real("1E5"), 1e5);
        assert_eq!(real("-.5+2"), -50.0);
    }

    proptest::proptest! {
        /// The fast path agrees with the nom grammar and the standard parser, on numbers
        /// and on near-numbers.
        #[test]
        fn fast_path_agrees_with_the_exact_parser(s in "[-+]?[0-9]{0,17}(\\.[0-9]{0,17})?([EeDd]?[-+]?[0-9]{0,4})?") {
            let fast = match fast_number(s.as_bytes()) {
                Fast::Done(n) => Some(n),
                Fast::NotANumber => None,
                Fast::Slow => parse_number_exact(s.as_bytes()),
            };
            proptest::prop_assert_eq!(fast, parse_number_exact(s.as_bytes()), "{:?}", s);
        }
    }

    #[test]
    fn integers_and_garbage() {
        assert_eq!(parse_number(b"10"), Some(Number::Int(10)));
        assert_eq!(parse_number(b"-7"), Some(Number::Int(-7)));
        for bad in [
            "1..5",
            "abc",
            "1.5x",
            ".",
            "-",
            "1.5E",
            "1e+",
            "E5",
            "1.2.3",
            "99999999999999999999",
        ] {
            assert_eq!(parse_number(bad.as_bytes()), None, "{bad}");
        }
        assert_eq!(parse_number(b"1e999"), None);
    }
}
