// A stable least-significant-digit radix sort of (cell key, particle index), 8 bits a pass, and
// the gathers that reorder the particle arrays by it. Stable by construction (each element's
// place within its block is its rank among the block's earlier elements of the same digit), so
// particles of one cell keep their previous order and the same input gives the same output on
// every run: no atomics decide an order, only integer counts.

const BLOCK: u32 = 256u;
const DIGITS: u32 = 256u;

struct Pass {
    n: u32,
    blocks: u32,
    shift: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> pass_: Pass;
@group(0) @binding(1) var<storage, read> keys_in: array<u32>;
@group(0) @binding(2) var<storage, read> vals_in: array<u32>;
@group(0) @binding(3) var<storage, read_write> keys_out: array<u32>;
@group(0) @binding(4) var<storage, read_write> vals_out: array<u32>;
// Digit-major counts: hist[d * blocks + b], then their exclusive prefix sums.
@group(0) @binding(5) var<storage, read_write> hist: array<u32>;

var<workgroup> counts: array<atomic<u32>, 256>;
var<workgroup> block_digits: array<u32, 256>;
var<workgroup> partial: array<u32, 256>;

fn digit(i: u32) -> u32 {
    return (keys_in[i] >> pass_.shift) & (DIGITS - 1u);
}

@compute @workgroup_size(256)
fn histogram(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    atomicStore(&counts[lid], 0u);
    workgroupBarrier();
    let i = wg.x * BLOCK + lid;
    if i < pass_.n {
        atomicAdd(&counts[digit(i)], 1u);
    }
    workgroupBarrier();
    hist[lid * pass_.blocks + wg.x] = atomicLoad(&counts[lid]);
}

// One workgroup: the exclusive prefix sum of all DIGITS × blocks counts, in order.
@compute @workgroup_size(256)
fn scan(@builtin(local_invocation_index) lid: u32) {
    let total = DIGITS * pass_.blocks;
    let seg = (total + 255u) / 256u;
    let lo = min(lid * seg, total);
    let hi = min(lo + seg, total);
    var sum = 0u;
    for (var k = lo; k < hi; k++) {
        sum += hist[k];
    }
    partial[lid] = sum;
    workgroupBarrier();
    if lid == 0u {
        var run = 0u;
        for (var t = 0u; t < 256u; t++) {
            let s = partial[t];
            partial[t] = run;
            run += s;
        }
    }
    workgroupBarrier();
    var run = partial[lid];
    for (var k = lo; k < hi; k++) {
        let c = hist[k];
        hist[k] = run;
        run += c;
    }
}

@compute @workgroup_size(256)
fn scatter(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let i = wg.x * BLOCK + lid;
    var d = DIGITS;
    if i < pass_.n {
        d = digit(i);
    }
    block_digits[lid] = d;
    workgroupBarrier();
    if i >= pass_.n {
        return;
    }
    var rank = 0u;
    for (var k = 0u; k < lid; k++) {
        if block_digits[k] == d {
            rank++;
        }
    }
    let dest = hist[d * pass_.blocks + wg.x] + rank;
    keys_out[dest] = keys_in[i];
    vals_out[dest] = vals_in[i];
}
