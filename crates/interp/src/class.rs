//! Impulse classes: 1/8A ... A (1.26–2.50 N·s) ... O and beyond, each twice the one before.

use std::fmt;

/// An impulse class. Index 0 is A (up to 2.5 N·s); −1, −2, −3 are 1/2A, 1/4A, 1/8A (1/8A
/// reaches down to 0); each step up doubles the range. Upper bounds are inclusive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ImpulseClass {
    index: i32,
}

const LAST_INDEX: i32 = 25; // Z

impl ImpulseClass {
    /// A class (`C`, `1/2A`) or an inclusive range of them (`C..G`): the lowest and the
    /// highest.
    ///
    /// ```
    /// use thrust_interp::ImpulseClass;
    /// let (low, high) = ImpulseClass::range("c..g")?;
    /// assert_eq!((low.to_string(), high.to_string()), ("C".into(), "G".into()));
    /// assert!(ImpulseClass::range("C..?").is_err());
    /// # Ok::<(), String>(())
    /// ```
    pub fn range(text: &str) -> Result<(ImpulseClass, ImpulseClass), String> {
        let parse = |letter: &str| {
            ImpulseClass::from_letter(letter).ok_or_else(|| {
                format!("--class {text}: use a letter (C), a fraction (1/2A) or a range (C..G)")
            })
        };
        match text.split_once("..") {
            Some((low, high)) => Ok((parse(low)?, parse(high)?)),
            None => parse(text).map(|class| (class, class)),
        }
    }

    /// The class of a total impulse, N·s.
    ///
    /// ```
    /// use thrust_interp::ImpulseClass;
    /// assert_eq!(ImpulseClass::of_impulse(2.5).to_string(), "A");
    /// assert_eq!(ImpulseClass::of_impulse(2.51).to_string(), "B");
    /// assert_eq!(ImpulseClass::of_impulse(0.3).to_string(), "1/8A");
    /// assert_eq!(ImpulseClass::of_impulse(6026.35).to_string(), "M");
    /// ```
    pub fn of_impulse(impulse_ns: f64) -> ImpulseClass {
        let mut index = -3;
        while index < LAST_INDEX && impulse_ns > (ImpulseClass { index }).upper_ns() {
            index += 1;
        }
        ImpulseClass { index }
    }

    /// The class written as a letter (`A`, `1/2A`, `M`).
    ///
    /// ```
    /// assert_eq!(thrust_interp::ImpulseClass::from_letter("1/4a").map(|c| c.to_string()), Some("1/4A".into()));
    /// assert_eq!(thrust_interp::ImpulseClass::from_letter("AA"), None);
    /// ```
    pub fn from_letter(letter: &str) -> Option<ImpulseClass> {
        let upper = letter.trim().to_ascii_uppercase();
        let index = match upper.as_str() {
            "1/8A" => -3,
            "1/4A" => -2,
            "1/2A" => -1,
            single if single.len() == 1 => {
                let byte = single.as_bytes()[0];
                if !byte.is_ascii_uppercase() {
                    return None;
                }
                i32::from(byte - b'A')
            }
            _ => return None,
        };
        Some(ImpulseClass { index })
    }

    /// Lower bound, N·s (exclusive; 0 for 1/8A).
    pub fn lower_ns(self) -> f64 {
        if self.index == -3 {
            0.0
        } else {
            ImpulseClass {
                index: self.index - 1,
            }
            .upper_ns()
        }
    }

    /// Upper bound, N·s (inclusive).
    pub fn upper_ns(self) -> f64 {
        2.5 * 2f64.powi(self.index)
    }

    /// How far `impulse_ns` lies into this class's range, percent.
    ///
    /// ```
    /// let c = thrust_interp::ImpulseClass::of_impulse(8.8172);
    /// assert!((c.percent_into(8.8172) - 76.344).abs() < 1e-9);
    /// ```
    pub fn percent_into(self, impulse_ns: f64) -> f64 {
        let (lower, upper) = (self.lower_ns(), self.upper_ns());
        100.0 * (impulse_ns - lower) / (upper - lower)
    }
}

impl fmt::Display for ImpulseClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            -3 => write!(f, "1/8A"),
            -2 => write!(f, "1/4A"),
            -1 => write!(f, "1/2A"),
            index => {
                let letter = u8::try_from(index).map_or('?', |i| char::from(b'A' + i.min(25)));
                write!(f, "{letter}")
            }
        }
    }
}

/// The class a designation claims: its letter after an optional leading total impulse
/// (`1281-K360-WH-13A` → K, `1/2A3T` → 1/2A, `C6-0` → C); `None` when it has no such shape.
///
/// ```
/// use thrust_interp::designation_class;
/// assert_eq!(designation_class("1/2A3T").map(|c| c.to_string()), Some("1/2A".into()));
/// assert_eq!(designation_class("1281-K360-WH-13A").map(|c| c.to_string()), Some("K".into()));
/// assert_eq!(designation_class("MicroMaxxII"), None);
/// ```
pub fn designation_class(designation: &str) -> Option<ImpulseClass> {
    let mut rest = designation.trim();
    if let Some((lead, tail)) = rest.split_once('-')
        && !lead.is_empty()
        && lead.bytes().all(|b| b.is_ascii_digit())
    {
        rest = tail;
    }
    for fraction in ["1/8A", "1/4A", "1/2A"] {
        if rest.len() >= 4 && rest[..4].eq_ignore_ascii_case(fraction) {
            return ImpulseClass::from_letter(fraction);
        }
    }
    let bytes = rest.as_bytes();
    match (bytes.first(), bytes.get(1)) {
        (Some(letter), Some(digit)) if letter.is_ascii_alphabetic() && digit.is_ascii_digit() => {
            ImpulseClass::from_letter(&rest[..1])
        }
        _ => None,
    }
}
