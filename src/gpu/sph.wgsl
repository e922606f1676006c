// The seed's scheme on the GPU: one neighbour loop and one pair function, the pass (momentum,
// continuity, correction, viscosity, density summation) and every run-fixed option chosen per
// pipeline by override constants — the GPU's form of the CPU core's type parameters. Mirrors
// src/core/{rates,riemann,kernel,correction,viscosity,summation,integrate}.rs; the CPU code's
// comments say why each term is what it is. No floating-point atomics: each particle gathers its
// own sums in a fixed order (cells in order, particles in sorted order within a cell).

override D: u32 = 2u;
// Which pair pass `pairs` runs: 0 momentum, 1 continuity, 2 correction, 3 viscosity, 4 density.
override PASS: u32 = 0u;
// 0 cubic spline, 1 Wendland C2.
override KERNEL: u32 = 0u;
// 0 mean ρ·mean c, 1 Roe (seed eq. 15), 2 Roe product.
override IMPEDANCE: u32 = 0u;
// Full dissipation (true) or the low-dissipation limiter with `params.eta`; the same for walls.
override FULL: bool = true;
override WALL_FULL: bool = true;
// Wall pressure: extrapolated (true) or clamped.
override EXTRAPOLATED: bool = true;
// Pressure jump of u*: dynamic (true) or total.
override DYNAMIC_JUMP: bool = true;
// 0 linear EOS, 1 Tait.
override EOS: u32 = 0u;
// Gravity added in the momentum pass (the Gravity effect).
override GRAVITY: bool = true;

const FLUID: u32 = 0xFFFFu;

struct Params {
    n: u32,
    n_cells: u32,
    n_solids: u32,
    _pad0: u32,
    dims: vec4<u32>,
    origin: vec4<f32>,
    gravity: vec4<f32>,
    cell: f32,
    support2: f32,
    h: f32,
    inv_h: f32,
    alpha: f32,
    rho0: f32,
    c0: f32,
    gamma: f32,
    dt: f32,
    gradient_scale: f32,
    mu: f32,
    eps: f32,
    eta: f32,
    wall_eta: f32,
    liquid_bound: f32,
    put_back_band: f32,
    lattice_sigma: f32,
    w0: f32,
    _pad1: f32,
    _pad2: f32,
}

struct Solid {
    min: vec4<f32>,
    max: vec4<f32>,
    // 0: a box tank (fluid inside), 1: a box obstacle (fluid outside).
    shape: u32,
    open_top: u32,
    sealed_low: u32,
    sealed_high: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
// Position (xyz) and mass (w).
@group(0) @binding(1) var<storage, read_write> X: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> V: array<vec4<f32>>;
// ρ, p, c, (unused).
@group(0) @binding(3) var<storage, read_write> S: array<vec4<f32>>;
// dv/dt from pressure (xyz) and dρ/dt (w).
@group(0) @binding(4) var<storage, read_write> A: array<vec4<f32>>;
// dv/dt held over the advection step (viscosity); w: scratch of the density summation.
@group(0) @binding(5) var<storage, read_write> AP: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> NRM: array<vec4<f32>>;
// Positions at binning: the pair geometry is frozen over the advection step, as on the CPU.
@group(0) @binding(7) var<storage, read_write> X0: array<vec4<f32>>;
// Kernel gradient correction B_i, rows as three vec4 per particle.
@group(0) @binding(8) var<storage, read_write> B: array<vec4<f32>>;
@group(0) @binding(9) var<storage, read_write> cell_start: array<u32>;
@group(0) @binding(10) var<storage, read_write> cell_end: array<u32>;
@group(0) @binding(11) var<storage, read_write> keys: array<u32>;
@group(0) @binding(12) var<storage, read_write> vals: array<u32>;
// [0] max fluid speed, [1] max c + |v| (bits of non-negative floats: their order is the
// floats' order, so atomicMax is exact and order-free), [2] first bad particle + 1 (atomicMin
// of an index), [3] put-backs, [4] deepest crossing (bits), [5] fluid particles counted.
@group(0) @binding(13) var<storage, read_write> reduce: array<atomic<u32>>;
@group(0) @binding(14) var<storage, read_write> solids: array<Solid>;
// Kind (FLUID or the owning solid) and id.
@group(0) @binding(15) var<storage, read_write> KI: array<vec4<u32>>;

fn is_fluid(i: u32) -> bool {
    return KI[i].x == FLUID;
}

// ---- kernel (src/core/kernel.rs) ----

fn kernel_value(r: f32) -> f32 {
    let q = r * params.inv_h;
    if KERNEL == 0u {
        var w = 0.0;
        if q < 1.0 {
            w = 2.0 / 3.0 - q * q + 0.5 * q * q * q;
        } else if q < 2.0 {
            let t = 2.0 - q;
            w = t * t * t / 6.0;
        }
        return params.alpha * w;
    }
    if q >= 2.0 {
        return 0.0;
    }
    let t = 1.0 - 0.5 * q;
    return params.alpha * t * t * t * t * (2.0 * q + 1.0);
}

// −dW/dr ≥ 0.
fn kernel_slope(r: f32) -> f32 {
    let q = r * params.inv_h;
    if KERNEL == 0u {
        var dw = 0.0;
        if q < 1.0 {
            dw = -2.0 * q + 1.5 * q * q;
        } else if q < 2.0 {
            let t = 2.0 - q;
            dw = -0.5 * t * t;
        }
        return -(params.alpha * dw * params.inv_h);
    }
    if q >= 2.0 {
        return 0.0;
    }
    let t = 1.0 - 0.5 * q;
    return -(params.alpha * (-5.0 * q * t * t * t) * params.inv_h);
}

// ---- equation of state (src/core/eos.rs) ----

fn eos_pressure(rho: f32) -> f32 {
    if EOS == 0u {
        return params.c0 * params.c0 * (rho - params.rho0);
    }
    return params.rho0 * params.c0 * params.c0 / params.gamma
        * (pow(rho / params.rho0, params.gamma) - 1.0);
}

fn eos_sound_speed(rho: f32) -> f32 {
    if EOS == 0u {
        return params.c0;
    }
    return params.c0 * pow(rho / params.rho0, 0.5 * (params.gamma - 1.0));
}

// ---- the pair problem (src/core/rates.rs solve_pair, src/core/riemann.rs) ----

struct Side {
    rho: f32,
    p: f32,
    c: f32,
    u: f32,
}

fn impedance(l: Side, r: Side) -> f32 {
    if IMPEDANCE == 0u {
        return 0.25 * (l.rho + r.rho) * (l.c + r.c);
    }
    let sl = sqrt(l.rho);
    let sr = sqrt(r.rho);
    if IMPEDANCE == 1u {
        return (r.c * r.rho * sr + l.c * l.rho * sl) / (sr + sl);
    }
    return sl * sr * (sl * l.c + sr * r.c) / (sl + sr);
}

struct Star {
    u: f32,
    p: f32,
}

fn solve(l: Side, r: Side, head: f32, wall: bool) -> Star {
    let z = impedance(l, r);
    var jump = l.p - r.p;
    if DYNAMIC_JUMP {
        jump = l.p - r.p - head;
    }
    let du = l.u - r.u;
    var full = FULL;
    var eta = params.eta;
    if wall {
        full = WALL_FULL;
        eta = params.wall_eta;
    }
    var z_diss = z;
    if !full {
        let rho_bar = 0.5 * (l.rho + r.rho);
        let c_bar = 0.5 * (l.c + r.c);
        z_diss = rho_bar * min(eta * max(du, 0.0), c_bar);
    }
    return Star(0.5 * (l.u + r.u) + jump / (2.0 * z), 0.5 * (l.p + r.p) + 0.5 * z_diss * du);
}

struct PairSolution {
    p_star: f32,
    rel: vec3<f32>,
}

// Fluid particle i with neighbour j (mirrored if a wall) at distance r along `unit`.
fn solve_pair(i: u32, j: u32, unit: vec3<f32>, r: f32) -> PairSolution {
    let si = S[i];
    let vi = V[i].xyz;
    let wall = KI[j].x != FLUID;
    var vj: vec3<f32>;
    var pj: f32;
    var rhoj: f32;
    var cj: f32;
    var head: f32;
    if !wall {
        let sj = S[j];
        vj = V[j].xyz;
        pj = sj.y;
        rhoj = sj.x;
        cj = sj.z;
        head = -0.5 * (si.x + sj.x) * (dot(params.gravity.xyz, unit) * r);
    } else {
        // Fixed solids only (the GPU path refuses moving ones): a_w = 0.
        let lift = dot(params.gravity.xyz, unit) * r;
        if EXTRAPOLATED {
            pj = max(si.y + si.x * lift, 0.0);
        } else {
            pj = max(si.y, 0.0) + si.x * max(lift, 0.0);
        }
        let n = NRM[j].xyz;
        let vw = V[j].xyz;
        if all(n == vec3<f32>(0.0)) {
            vj = vw * 2.0 - vi;
        } else {
            vj = vi - n * (2.0 * dot(vi - vw, n));
        }
        rhoj = si.x;
        cj = si.z;
        head = si.y - pj;
    }
    let left = Side(si.x, si.y, si.z, dot(vi, unit));
    let right = Side(rhoj, pj, cj, dot(vj, unit));
    let star = solve(left, right, head, wall);
    let rel = (vi - vj) * 0.5 + unit * (0.5 * (left.u + right.u) - star.u);
    return PairSolution(star.p, rel);
}

// ---- the neighbour loop ----

fn cell_coords(p: vec3<f32>) -> vec3<i32> {
    let c = vec3<i32>(floor((p - params.origin.xyz) / params.cell));
    return clamp(c, vec3<i32>(0), vec3<i32>(params.dims.xyz) - vec3<i32>(1));
}

fn cell_key(c: vec3<i32>) -> u32 {
    return u32(c.x) + params.dims.x * (u32(c.y) + params.dims.y * u32(c.z));
}

struct Sums {
    v: vec3<f32>,
    s: f32,
    wall: f32,
    m0: vec3<f32>,
    m1: vec3<f32>,
    m2: vec3<f32>,
}

fn b_times(i: u32, u: vec3<f32>) -> vec3<f32> {
    let r0 = B[3u * i].xyz;
    let r1 = B[3u * i + 1u].xyz;
    let r2 = B[3u * i + 2u].xyz;
    return vec3<f32>(dot(r0, u), dot(r1, u), dot(r2, u));
}

// One pair's contribution to fluid particle i's sums, by PASS.
fn add_pair(i: u32, j: u32, unit: vec3<f32>, r: f32, sums: ptr<function, Sums>) {
    let dw = kernel_slope(r);
    let sj = S[j];
    let vol_j = X[j].w / sj.x;
    if PASS == 0u {
        let sol = solve_pair(i, j, unit, r);
        (*sums).v += unit * (dw * vol_j * sol.p_star);
    } else if PASS == 1u {
        let sol = solve_pair(i, j, unit, r);
        (*sums).s += vol_j * dw * dot(sol.rel, b_times(i, unit));
    } else if PASS == 2u {
        let k = vol_j * r * dw;
        (*sums).m0 += unit * (unit.x * k);
        (*sums).m1 += unit * (unit.y * k);
        (*sums).m2 += unit * (unit.z * k);
    } else if PASS == 3u {
        let k = vol_j * dw / (r + params.eps);
        let vi = V[i].xyz;
        if KI[j].x == FLUID {
            (*sums).v += (vi - V[j].xyz) * k;
        } else {
            let rel = vi - (V[j].xyz * 2.0 - vi);
            (*sums).v += rel * k;
        }
    } else {
        let w = kernel_value(r);
        if KI[j].x == FLUID {
            (*sums).s += X[j].w * w;
        } else {
            var lift = dot(params.gravity.xyz, unit) * r;
            if !EXTRAPOLATED {
                lift = max(lift, 0.0);
            }
            let si = S[i];
            (*sums).wall += X[j].w / sj.x * (1.0 + lift / (si.z * si.z)) * w;
        }
    }
}

fn gather_pairs(i: u32) -> Sums {
    var sums = Sums(vec3<f32>(0.0), 0.0, 0.0, vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    let xi = X0[i].xyz;
    let c = cell_coords(xi);
    var z_lo = 0;
    var z_hi = 0;
    if D == 3u {
        z_lo = -1;
        z_hi = 1;
    }
    let hi = vec3<i32>(params.dims.xyz) - vec3<i32>(1);
    for (var dz = z_lo; dz <= z_hi; dz++) {
        for (var dy = -1; dy <= 1; dy++) {
            for (var dx = -1; dx <= 1; dx++) {
                let cc = c + vec3<i32>(dx, dy, dz);
                if any(cc < vec3<i32>(0)) || any(cc > hi) {
                    continue;
                }
                let key = cell_key(cc);
                let end = cell_end[key];
                for (var j = cell_start[key]; j < end; j++) {
                    if j == i {
                        continue;
                    }
                    let d = X0[j].xyz - xi;
                    let r2 = dot(d, d);
                    if r2 < params.support2 && r2 > 0.0 {
                        let r = sqrt(r2);
                        add_pair(i, j, d / r, r, &sums);
                    }
                }
            }
        }
    }
    return sums;
}

// B = M⁻¹ blended to the identity where the support is truncated (src/core/correction.rs).
fn blended_inverse(m0: vec3<f32>, m1: vec3<f32>, m2: vec3<f32>, i: u32) {
    var det: f32;
    var inv0 = vec3<f32>(1.0, 0.0, 0.0);
    var inv1 = vec3<f32>(0.0, 1.0, 0.0);
    var inv2 = vec3<f32>(0.0, 0.0, 1.0);
    if D == 2u {
        det = m0.x * m1.y - m0.y * m1.x;
    } else {
        det = m0.x * (m1.y * m2.z - m1.z * m2.y) - m0.y * (m1.x * m2.z - m1.z * m2.x)
            + m0.z * (m1.x * m2.y - m1.y * m2.x);
    }
    var b0 = vec3<f32>(1.0, 0.0, 0.0);
    var b1 = vec3<f32>(0.0, 1.0, 0.0);
    var b2 = vec3<f32>(0.0, 0.0, 1.0);
    // `det > 0.0` is false for NaN too.
    if det > 0.0 && det >= 1e-12 {
        let lambda = pow(det, 1.0 / f32(D));
        let t = clamp((lambda - 0.6) / (0.9 - 0.6), 0.0, 1.0);
        let w = t * t * (3.0 - 2.0 * t);
        let inv_det = 1.0 / det;
        if D == 2u {
            inv0 = vec3<f32>(m1.y * inv_det, -m0.y * inv_det, 0.0);
            inv1 = vec3<f32>(-m1.x * inv_det, m0.x * inv_det, 0.0);
        } else {
            inv0 = vec3<f32>(m1.y * m2.z - m1.z * m2.y, m0.z * m2.y - m0.y * m2.z,
                m0.y * m1.z - m0.z * m1.y) * inv_det;
            inv1 = vec3<f32>(m1.z * m2.x - m1.x * m2.z, m0.x * m2.z - m0.z * m2.x,
                m0.z * m1.x - m0.x * m1.z) * inv_det;
            inv2 = vec3<f32>(m1.x * m2.y - m1.y * m2.x, m0.y * m2.x - m0.x * m2.y,
                m0.x * m1.y - m0.y * m1.x) * inv_det;
        }
        let finite = all(abs(inv0) < vec3<f32>(3.0e38)) && all(abs(inv1) < vec3<f32>(3.0e38))
            && all(abs(inv2) < vec3<f32>(3.0e38));
        if finite && w > 0.0 {
            b0 = inv0 * w + vec3<f32>(1.0, 0.0, 0.0) * (1.0 - w);
            b1 = inv1 * w + vec3<f32>(0.0, 1.0, 0.0) * (1.0 - w);
            if D == 3u {
                b2 = inv2 * w + vec3<f32>(0.0, 0.0, 1.0) * (1.0 - w);
            }
        }
    }
    B[3u * i] = vec4<f32>(b0, 0.0);
    B[3u * i + 1u] = vec4<f32>(b1, 0.0);
    B[3u * i + 2u] = vec4<f32>(b2, 0.0);
}

// The pair pass chosen by PASS, one thread per particle.
@compute @workgroup_size(64)
fn pairs(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n {
        return;
    }
    if !is_fluid(i) {
        if PASS == 0u {
            A[i] = vec4<f32>(0.0, 0.0, 0.0, A[i].w);
        } else if PASS == 1u {
            A[i].w = 0.0;
        } else if PASS == 2u {
            B[3u * i] = vec4<f32>(1.0, 0.0, 0.0, 0.0);
            B[3u * i + 1u] = vec4<f32>(0.0, 1.0, 0.0, 0.0);
            B[3u * i + 2u] = vec4<f32>(0.0, 0.0, 1.0, 0.0);
        } else if PASS == 3u {
            AP[i] = vec4<f32>(0.0);
        } else {
            AP[i].w = S[i].x;
        }
        return;
    }
    let sums = gather_pairs(i);
    let si = S[i];
    if PASS == 0u {
        var a = sums.v * (-2.0 * params.gradient_scale / si.x);
        if GRAVITY {
            a += params.gravity.xyz;
        }
        A[i] = vec4<f32>(a, A[i].w);
    } else if PASS == 1u {
        A[i].w = 2.0 * si.x * sums.s;
    } else if PASS == 2u {
        blended_inverse(sums.m0, sums.m1, sums.m2, i);
    } else if PASS == 3u {
        AP[i] = vec4<f32>(sums.v * (-2.0 * params.mu / si.x), 0.0);
    } else {
        let mass = X[i].w;
        let sum = mass * params.w0 + sums.s;
        let own = mass / si.x * params.w0;
        AP[i].w = max(sum / max(params.lattice_sigma - sums.wall, own), params.rho0);
    }
}

// ---- per-particle stages (src/core/integrate.rs, src/sim/stages.rs) ----

// The density summation's result into ρ, then p and c.
@compute @workgroup_size(64)
fn take_summed_density(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n || !is_fluid(i) {
        return;
    }
    let rho = AP[i].w;
    let p = eos_pressure(rho);
    S[i] = vec4<f32>(rho, p, eos_sound_speed(rho), 0.0);
}

// ρ += ½Δt·dρ/dt, then p and c.
@compute @workgroup_size(64)
fn half_kick_density_and_pressure(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n || !is_fluid(i) {
        return;
    }
    let rho = S[i].x + A[i].w * (0.5 * params.dt);
    let p = eos_pressure(rho);
    S[i] = vec4<f32>(rho, p, eos_sound_speed(rho), 0.0);
}

// v += Δt·(dv/dt + held dv/dt) for fluid, x += ½Δt·v for every particle.
@compute @workgroup_size(64)
fn kick_velocity_half_drift(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n {
        return;
    }
    var v = V[i].xyz;
    if is_fluid(i) {
        v += (A[i].xyz + AP[i].xyz) * params.dt;
        V[i] = vec4<f32>(v, 0.0);
    }
    X[i] = vec4<f32>(X[i].xyz + v * (0.5 * params.dt), X[i].w);
}

// Where a point is beyond a box tank's walls (the wall furthest beyond; negative inside).
fn tank_beyond(s: Solid, p: vec3<f32>, n: ptr<function, vec3<f32>>) -> f32 {
    var best = -3.0e38;
    for (var k = 0u; k < D; k++) {
        let lidded = !(s.open_top != 0u && k == D - 1u);
        let low = s.min[k] - p[k];
        if low > best {
            best = low;
            *n = vec3<f32>(0.0);
            (*n)[k] = 1.0;
        }
        let high = p[k] - s.max[k];
        if lidded && high > best {
            best = high;
            *n = vec3<f32>(0.0);
            (*n)[k] = -1.0;
        }
    }
    return best;
}

fn box_distance(s: Solid, p: vec3<f32>) -> f32 {
    var outside = 0.0;
    var inside = -3.0e38;
    for (var k = 0u; k < D; k++) {
        let c = 0.5 * (s.min[k] + s.max[k]);
        let half = 0.5 * (s.max[k] - s.min[k]);
        let q = abs(p[k] - c) - half;
        outside += max(q, 0.0) * max(q, 0.0);
        inside = max(inside, q);
    }
    return sqrt(outside) + min(inside, 0.0);
}

// How far p is inside a box obstacle and the normal to put it out through (src/geometry/solid.rs
// push_out): through the nearest open face where some faces rest on a tank wall.
fn obstacle_depth(s: Solid, p: vec3<f32>, n: ptr<function, vec3<f32>>) -> f32 {
    if (s.sealed_low | s.sealed_high) != 0u {
        for (var k = 0u; k < D; k++) {
            let lo_sealed = (s.sealed_low >> k) & 1u;
            let hi_sealed = (s.sealed_high >> k) & 1u;
            if (p[k] <= s.min[k] && lo_sealed == 0u) || (p[k] >= s.max[k] && hi_sealed == 0u) {
                return 0.0;
            }
        }
        var best = 3.0e38;
        var found = false;
        for (var k = 0u; k < D; k++) {
            let lo_sealed = (s.sealed_low >> k) & 1u;
            let hi_sealed = (s.sealed_high >> k) & 1u;
            let low = p[k] - s.min[k];
            if lo_sealed == 0u && (!found || low < best) {
                best = low;
                found = true;
                *n = vec3<f32>(0.0);
                (*n)[k] = -1.0;
            }
            let high = s.max[k] - p[k];
            if hi_sealed == 0u && (!found || high < best) {
                best = high;
                found = true;
                *n = vec3<f32>(0.0);
                (*n)[k] = 1.0;
            }
        }
        if !found {
            return 0.0;
        }
        return best;
    }
    let depth = -box_distance(s, p);
    if depth <= 0.0 {
        return 0.0;
    }
    var g = vec3<f32>(0.0);
    for (var k = 0u; k < D; k++) {
        var a = p;
        var b = p;
        a[k] += 1e-4;
        b[k] -= 1e-4;
        g[k] = box_distance(s, a) - box_distance(s, b);
    }
    let len = length(g);
    if !(len > 0.0) {
        return 0.0;
    }
    *n = g * (1.0 / len);
    return depth;
}

// ρ += ½Δt·dρ/dt, x += ½Δt·v, then the put-back net (src/sim/stages.rs PutBack).
@compute @workgroup_size(64)
fn half_kick_density_half_drift(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n {
        return;
    }
    var x = X[i].xyz + V[i].xyz * (0.5 * params.dt);
    if !is_fluid(i) {
        X[i] = vec4<f32>(x, X[i].w);
        return;
    }
    S[i].x = S[i].x + A[i].w * (0.5 * params.dt);
    var v = V[i].xyz;
    var put_back = false;
    var deepest = 0.0;
    for (var s = 0u; s < params.n_solids; s++) {
        let solid = solids[s];
        var n = vec3<f32>(0.0);
        var depth = 0.0;
        if solid.shape == 0u {
            depth = tank_beyond(solid, x, &n);
        } else {
            depth = obstacle_depth(solid, x, &n);
        }
        if depth <= 0.0 {
            continue;
        }
        deepest = max(deepest, depth);
        if depth <= params.put_back_band {
            continue;
        }
        x += n * depth;
        let vn = dot(v, n);
        if vn < 0.0 {
            v -= n * vn;
        }
        put_back = true;
    }
    X[i] = vec4<f32>(x, X[i].w);
    V[i] = vec4<f32>(v, 0.0);
    if put_back {
        atomicAdd(&reduce[3], 1u);
    }
    if deepest > 0.0 {
        atomicMax(&reduce[4], bitcast<u32>(deepest));
    }
}

// The step limits' maxima and the guard's first bad particle (src/sim/stages.rs guard).
@compute @workgroup_size(64)
fn measure(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n || !is_fluid(i) {
        return;
    }
    let v = V[i].xyz;
    let s = S[i];
    let speed = length(v);
    let x = X[i].xyz;
    atomicMax(&reduce[0], bitcast<u32>(speed));
    atomicMax(&reduce[1], bitcast<u32>(s.z + speed));
    let finite = all(abs(x) < vec3<f32>(3.0e38)) && all(abs(v) < vec3<f32>(3.0e38))
        && abs(s.x) < 3.0e38 && abs(s.y) < 3.0e38;
    let bad = !finite || !(s.x > 0.0) || !(abs((s.x - params.rho0) / params.rho0) <= params.liquid_bound);
    if bad {
        atomicMin(&reduce[2], i + 1u);
    }
}

// ---- binning: cell keys, cell ranges after the sort ----

@compute @workgroup_size(64)
fn cell_keys(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n {
        return;
    }
    keys[i] = cell_key(cell_coords(X[i].xyz));
    vals[i] = i;
}

@compute @workgroup_size(64)
fn clear_cells(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let c = gid.x + gid.y * nwg.x * 64u;
    if c >= params.n_cells {
        return;
    }
    cell_start[c] = 0u;
    cell_end[c] = 0u;
}

@compute @workgroup_size(64)
fn cell_ranges(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let i = gid.x + gid.y * nwg.x * 64u;
    if i >= params.n {
        return;
    }
    let k = keys[i];
    if i == 0u || keys[i - 1u] != k {
        cell_start[k] = i;
    }
    if i + 1u == params.n || keys[i + 1u] != k {
        cell_end[k] = i + 1u;
    }
}
