//! A C² cubic spline through the centerline points, parametrised by cumulative chord length t
//! (so a vessel that turns back on itself is a curve like any other), with not-a-knot ends:
//! its position error is O(Δ⁴) and its curvature O(Δ²) for point spacing Δ, including near the
//! ends (natural ends would force zero curvature there, an O(Δ²) position error at the ends of
//! a bend). Two points give the straight line, three a parabola. The radius is splined the
//! same way, so the offset walls turn as smoothly as the centerline.

/// Second derivatives of the not-a-knot cubic spline of f over the knots t (n ≥ 2).
fn second_derivatives(t: &[f64], f: &[f64]) -> Vec<f64> {
    let n = t.len();
    if n == 2 {
        return vec![0.0; 2];
    }
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let slope: Vec<f64> = (0..n - 1).map(|i| (f[i + 1] - f[i]) / h[i]).collect();
    if n == 3 {
        // One parabola through the three points.
        let m = 2.0 * (slope[1] - slope[0]) / (h[0] + h[1]);
        return vec![m; 3];
    }
    // Unknowns M_1 … M_{n−2}; rows i = 1 … n−2 of h_{i−1}M_{i−1} + 2(h_{i−1}+h_i)M_i + h_iM_{i+1}
    // = 6(slope_i − slope_{i−1}), with M_0 and M_{n−1} eliminated by continuity of f''' at t_1
    // and t_{n−2}.
    let m = n - 2;
    let (mut a, mut b, mut c, mut d) = (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    for k in 0..m {
        let i = k + 1;
        a[k] = h[i - 1];
        b[k] = 2.0 * (h[i - 1] + h[i]);
        c[k] = h[i];
        d[k] = 6.0 * (slope[i] - slope[i - 1]);
    }
    let (h0, h1) = (h[0], h[1]);
    b[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
    c[0] = (h1 * h1 - h0 * h0) / h1;
    let (p, q) = (h[n - 3], h[n - 2]);
    b[m - 1] = (p + q) * (2.0 * p + q) / p;
    a[m - 1] = (p * p - q * q) / p;
    // Thomas algorithm.
    for k in 1..m {
        let w = a[k] / b[k - 1];
        b[k] -= w * c[k - 1];
        d[k] -= w * d[k - 1];
    }
    let mut inner = vec![0.0; m];
    inner[m - 1] = d[m - 1] / b[m - 1];
    for k in (0..m - 1).rev() {
        inner[k] = (d[k] - c[k] * inner[k + 1]) / b[k];
    }
    let mut out = Vec::with_capacity(n);
    out.push(inner[0] + h0 * (inner[0] - inner[1]) / h1);
    out.extend_from_slice(&inner);
    out.push(inner[m - 1] + q * (inner[m - 1] - inner[m - 2]) / p);
    out
}

/// One splined quantity.
#[derive(Clone, Debug)]
struct Cubic {
    f: Vec<f64>,
    m: Vec<f64>,
}

impl Cubic {
    fn new(t: &[f64], f: &[f64]) -> Self {
        Self {
            f: f.to_vec(),
            m: second_derivatives(t, f),
        }
    }
    /// Value, first and second derivative on interval i at local offset u = t − t_i.
    fn eval(&self, i: usize, h: f64, u: f64) -> [f64; 3] {
        let (f0, f1, m0, m1) = (self.f[i], self.f[i + 1], self.m[i], self.m[i + 1]);
        let v = h - u;
        let value = (m0 * v * v * v + m1 * u * u * u) / (6.0 * h)
            + (f0 / h - m0 * h / 6.0) * v
            + (f1 / h - m1 * h / 6.0) * u;
        let d1 = (-m0 * v * v + m1 * u * u) / (2.0 * h) + (f1 - f0) / h - (m1 - m0) * h / 6.0;
        let d2 = (m0 * v + m1 * u) / h;
        [value, d1, d2]
    }
}

/// Position and radius splines of a planar centerline.
#[derive(Clone, Debug)]
pub struct CenterlineSpline {
    /// Knots: cumulative chord length at each point (t_0 = 0).
    pub t: Vec<f64>,
    x: Cubic,
    y: Cubic,
    r: Cubic,
}

/// The spline's state at one parameter value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SplinePoint {
    pub p: [f64; 2],
    /// dp/dt and d²p/dt².
    pub d1: [f64; 2],
    pub d2: [f64; 2],
    pub r: f64,
    /// dr/dt.
    pub dr: f64,
}

impl SplinePoint {
    /// Unit tangent (along increasing t).
    pub fn tangent(&self) -> [f64; 2] {
        let n = self.d1[0].hypot(self.d1[1]);
        [self.d1[0] / n, self.d1[1] / n]
    }
    /// Unit normal: the tangent turned by +90°.
    pub fn normal(&self) -> [f64; 2] {
        let t = self.tangent();
        [-t[1], t[0]]
    }
    /// Signed curvature κ (> 0 turning towards the normal).
    pub fn curvature(&self) -> f64 {
        let [a, b] = self.d1;
        let [c, d] = self.d2;
        (a * d - b * c) / (a * a + b * b).powf(1.5)
    }
}

impl CenterlineSpline {
    /// Needs ≥ 2 distinct consecutive points (checked by the caller).
    pub fn new(points: &[[f64; 2]], radius: &[f64]) -> Self {
        let mut t = Vec::with_capacity(points.len());
        t.push(0.0);
        for w in points.windows(2) {
            let last = t[t.len() - 1];
            t.push(last + (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]));
        }
        let xs: Vec<f64> = points.iter().map(|p| p[0]).collect();
        let ys: Vec<f64> = points.iter().map(|p| p[1]).collect();
        Self {
            x: Cubic::new(&t, &xs),
            y: Cubic::new(&t, &ys),
            r: Cubic::new(&t, radius),
            t,
        }
    }

    /// Total chord length.
    pub fn length(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// Index of the interval holding t.
    pub fn interval(&self, t: f64) -> usize {
        self.t
            .partition_point(|&k| k <= t)
            .clamp(1, self.t.len() - 1)
            - 1
    }

    pub fn at(&self, t: f64) -> SplinePoint {
        let i = self.interval(t);
        let h = self.t[i + 1] - self.t[i];
        let u = t - self.t[i];
        let [x, dx, ddx] = self.x.eval(i, h, u);
        let [y, dy, ddy] = self.y.eval(i, h, u);
        let [r, dr, _] = self.r.eval(i, h, u);
        SplinePoint {
            p: [x, y],
            d1: [dx, dy],
            d2: [ddx, ddy],
            r,
            dr,
        }
    }
}

/// Linear interpolation of per-point values at t over the knots.
pub(super) fn linear(knots: &[f64], values: &[f64], t: f64) -> f64 {
    let i = knots.partition_point(|&k| k <= t).clamp(1, knots.len() - 1) - 1;
    let h = knots[i + 1] - knots[i];
    let f = ((t - knots[i]) / h).clamp(0.0, 1.0);
    values[i] + (values[i + 1] - values[i]) * f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_cubics_and_converges_at_fourth_order_on_a_circle() {
        // Not-a-knot reproduces any cubic exactly.
        let t = [0.0, 0.7, 1.1, 2.0, 3.5, 3.9];
        let f: Vec<f64> = t
            .iter()
            .map(|&x| 1.0 - x + 0.5 * x * x - 0.2 * x * x * x)
            .collect();
        let c = Cubic::new(&t, &f);
        for k in 0..=100 {
            let x = 3.9 * k as f64 / 100.0;
            let i = t.partition_point(|&v| v <= x).clamp(1, t.len() - 1) - 1;
            let exact = 1.0 - x + 0.5 * x * x - 0.2 * x * x * x;
            let [v, d1, d2] = c.eval(i, t[i + 1] - t[i], x - t[i]);
            assert!((v - exact).abs() < 1e-12, "{v} {exact}");
            assert!((d1 - (-1.0 + x - 0.6 * x * x)).abs() < 1e-11);
            assert!((d2 - (1.0 - 1.2 * x)).abs() < 1e-10);
        }
        // Points on a unit quarter circle: the spline's distance from the centre tends to 1
        // as Δ⁴.
        let error = |n: usize| {
            let pts: Vec<[f64; 2]> = (0..=n)
                .map(|k| {
                    let a = 1.5 * k as f64 / n as f64;
                    [a.cos(), a.sin()]
                })
                .collect();
            let s = CenterlineSpline::new(&pts, &vec![0.1; n + 1]);
            (0..=1000)
                .map(|k| {
                    let p = s.at(s.length() * k as f64 / 1000.0).p;
                    (p[0].hypot(p[1]) - 1.0).abs()
                })
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (error(8), error(16));
        let order = (e1 / e2).log2();
        assert!(order > 3.7, "order {order} ({e1:e}, {e2:e})");
    }
}
