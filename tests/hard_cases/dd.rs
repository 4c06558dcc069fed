//! Double-double arithmetic (about 106 significant bits): the higher-precision
//! reference the hard-case tests measure the `f64` code against.
//!
//! A value is an unevaluated sum `hi + lo` with `|lo| ≤ ulp(hi)/2`; sums and products
//! use the error-free transformations TwoSum and TwoProd (`f64::mul_add`), after
//! Dekker (1971) and the QD library (Hida, Li, Bailey 2001). Every `f64` input converts
//! exactly, so differences such as `o − c` are exact.

use glam::DVec3;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A double-double number.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd { hi: s, lo: (a - (s - bb)) + (b - bb) }
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd { hi: s, lo: b - (s - a) }
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    pub fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::ZERO;
        }
        // One Newton step from the f64 root doubles the precision.
        let x = self.hi.sqrt();
        let xx = Dd::from(x) * Dd::from(x);
        let r = (self - xx).hi / (2.0 * x);
        quick_two_sum(x, r)
    }

    pub fn abs(self) -> Dd {
        if self.hi < 0.0 {
            -self
        } else {
            self
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let s = two_sum(self.hi, b.hi);
        let t = two_sum(self.lo, b.lo);
        let s = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(s.hi, s.lo + t.lo)
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let p = self.hi * b.hi;
        let e = self.hi.mul_add(b.hi, -p);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        quick_two_sum(p, e)
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::from(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::from(q2);
        let q3 = r.hi / b.hi;
        quick_two_sum(q1, q2) + Dd::from(q3)
    }
}

/// A vector of double-doubles.
#[derive(Clone, Copy, Debug)]
pub struct V3 {
    pub x: Dd,
    pub y: Dd,
    pub z: Dd,
}

impl V3 {
    pub fn from(v: DVec3) -> V3 {
        V3 { x: Dd::from(v.x), y: Dd::from(v.y), z: Dd::from(v.z) }
    }
    pub fn to_f64(self) -> DVec3 {
        DVec3::new(self.x.to_f64(), self.y.to_f64(), self.z.to_f64())
    }
    pub fn dot(self, b: V3) -> Dd {
        self.x * b.x + self.y * b.y + self.z * b.z
    }
    pub fn scale(self, s: Dd) -> V3 {
        V3 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
    pub fn div(self, b: V3) -> V3 {
        V3 { x: self.x / b.x, y: self.y / b.y, z: self.z / b.z }
    }
    pub fn length(self) -> Dd {
        self.dot(self).sqrt()
    }
}

impl Add for V3 {
    type Output = V3;
    fn add(self, b: V3) -> V3 {
        V3 { x: self.x + b.x, y: self.y + b.y, z: self.z + b.z }
    }
}

impl Sub for V3 {
    type Output = V3;
    fn sub(self, b: V3) -> V3 {
        V3 { x: self.x - b.x, y: self.y - b.y, z: self.z - b.z }
    }
}

/// The reference `|f + t·d|² = r²` in double-double: the discriminant `(f·d)² −
/// (d·d)(f·f − r²)` (its sign decides hit or miss) and the two roots.
pub fn roots(f: V3, d: V3, r: Dd) -> (Dd, Option<(Dd, Dd)>) {
    let a = d.dot(d);
    let b = f.dot(d);
    let c = f.dot(f) - r * r;
    let disc = b * b - a * c;
    if disc.hi < 0.0 {
        return (disc, None);
    }
    let s = disc.sqrt();
    (disc, Some(((-b - s) / a, (-b + s) / a)))
}

/// The reference distance of `p` from the sphere `|x − c| = r`.
pub fn sphere_residual(p: DVec3, c: DVec3, r: f64) -> f64 {
    ((V3::from(p) - V3::from(c)).length() - Dd::from(r)).abs().to_f64()
}

#[test]
fn double_double_resolves_what_f64_rounds_away() {
    let x = Dd::from(1.0) + Dd::from(1e-20);
    assert_eq!((x - Dd::from(1.0)).to_f64(), 1e-20);
    let y = Dd::from(2.0).sqrt();
    assert!(((y * y) - Dd::from(2.0)).to_f64().abs() < 1e-30);
    let q = Dd::from(1.0) / Dd::from(3.0);
    assert!((q * Dd::from(3.0) - Dd::from(1.0)).to_f64().abs() < 1e-31);
}
