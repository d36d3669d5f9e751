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
pub fn parse_number(text: &[u8]) -> Option<Number> {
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
