//! Exact solution of the 1D Riemann problem for an ideal gas (Toro 2009, ch. 4): Newton iteration
//! on the pressure function for the star state, then sampling of the self-similar wave fan.

/// A primitive state (ρ, u, p).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

/// The Riemann problem with its solved star region.
#[derive(Clone, Copy, Debug)]
pub struct ExactRiemann {
    pub left: Primitive,
    pub right: Primitive,
    pub gamma: f64,
    pub p_star: f64,
    pub u_star: f64,
}

impl ExactRiemann {
    /// Solves the star region; panics only if the data create a vacuum (not the case for Sod).
    pub fn new(left: Primitive, right: Primitive, gamma: f64) -> Self {
        let (cl, cr) = (
            (gamma * left.p / left.rho).sqrt(),
            (gamma * right.p / right.rho).sqrt(),
        );
        assert!(
            2.0 / (gamma - 1.0) * (cl + cr) > right.u - left.u,
            "initial data generate a vacuum"
        );
        let f = |p: f64, s: &Primitive, c: f64| -> (f64, f64) {
            if p > s.p {
                let a = 2.0 / ((gamma + 1.0) * s.rho);
                let b = (gamma - 1.0) / (gamma + 1.0) * s.p;
                let q = (a / (p + b)).sqrt();
                ((p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (b + p)))
            } else {
                let pr = p / s.p;
                (
                    2.0 * c / (gamma - 1.0) * (pr.powf((gamma - 1.0) / (2.0 * gamma)) - 1.0),
                    1.0 / (s.rho * c) * pr.powf(-(gamma + 1.0) / (2.0 * gamma)),
                )
            }
        };
        // Two-rarefaction guess (Toro 4.46), then Newton.
        let z = (gamma - 1.0) / (2.0 * gamma);
        let mut p = ((cl + cr - 0.5 * (gamma - 1.0) * (right.u - left.u))
            / (cl / left.p.powf(z) + cr / right.p.powf(z)))
        .powf(1.0 / z);
        for _ in 0..100 {
            let (fl, dl) = f(p, &left, cl);
            let (fr, dr) = f(p, &right, cr);
            let dp = (fl + fr + right.u - left.u) / (dl + dr);
            let next = (p - dp).max(1e-12);
            let converged = (next - p).abs() / (0.5 * (next + p)) < 1e-14;
            p = next;
            if converged {
                break;
            }
        }
        let (fl, _) = f(p, &left, cl);
        let (fr, _) = f(p, &right, cr);
        let u = 0.5 * (left.u + right.u) + 0.5 * (fr - fl);
        Self {
            left,
            right,
            gamma,
            p_star: p,
            u_star: u,
        }
    }

    /// Sod's problem: (ρ, u, p) = (1, 0, 1) | (0.125, 0, 0.1), γ = 1.4.
    pub fn sod() -> Self {
        Self::new(
            Primitive {
                rho: 1.0,
                u: 0.0,
                p: 1.0,
            },
            Primitive {
                rho: 0.125,
                u: 0.0,
                p: 0.1,
            },
            1.4,
        )
    }

    /// The state at similarity coordinate s = (x − x0)/t.
    pub fn sample(&self, s: f64) -> Primitive {
        let g = self.gamma;
        let (ps, us) = (self.p_star, self.u_star);
        let side = |st: &Primitive, sign: f64| -> Primitive {
            // sign = −1 for the left wave, +1 for the right one.
            let c = (g * st.p / st.rho).sqrt();
            if ps > st.p {
                let shock = st.u
                    + sign * c * ((g + 1.0) / (2.0 * g) * ps / st.p + (g - 1.0) / (2.0 * g)).sqrt();
                if sign * (s - shock) > 0.0 {
                    *st
                } else {
                    let r = ps / st.p;
                    let rho =
                        st.rho * (r + (g - 1.0) / (g + 1.0)) / ((g - 1.0) / (g + 1.0) * r + 1.0);
                    Primitive { rho, u: us, p: ps }
                }
            } else {
                let c_star = c * (ps / st.p).powf((g - 1.0) / (2.0 * g));
                let head = st.u + sign * c;
                let tail = us + sign * c_star;
                if sign * (s - head) > 0.0 {
                    *st
                } else if sign * (s - tail) < 0.0 {
                    Primitive {
                        rho: st.rho * (ps / st.p).powf(1.0 / g),
                        u: us,
                        p: ps,
                    }
                } else {
                    // Inside the fan.
                    let u = 2.0 / (g + 1.0) * (-sign * c + (g - 1.0) / 2.0 * st.u + s);
                    let base = 2.0 / (g + 1.0) - sign * (g - 1.0) / ((g + 1.0) * c) * (st.u - s);
                    let base = base.max(0.0);
                    Primitive {
                        rho: st.rho * base.powf(2.0 / (g - 1.0)),
                        u,
                        p: st.p * base.powf(2.0 * g / (g - 1.0)),
                    }
                }
            }
        };
        if s <= us {
            side(&self.left, -1.0)
        } else {
            side(&self.right, 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sod_star_state_matches_toro_table_4_3() {
        let r = ExactRiemann::sod();
        assert!((r.p_star - 0.30313).abs() < 1e-5, "p* = {}", r.p_star);
        assert!((r.u_star - 0.92745).abs() < 1e-5, "u* = {}", r.u_star);
        // Star densities either side of the contact.
        assert!((r.sample(r.u_star - 1e-9).rho - 0.42632).abs() < 1e-5);
        assert!((r.sample(r.u_star + 1e-9).rho - 0.26557).abs() < 1e-5);
        // Far field untouched; shock at 1.75216.
        assert_eq!(r.sample(-2.0).rho, 1.0);
        assert!((r.sample(1.7521).rho - 0.26557).abs() < 1e-5);
        assert_eq!(r.sample(1.7523).rho, 0.125);
    }
}
