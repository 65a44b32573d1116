//! The amplitude of a free oscillation, for the energy tests (`tests/coupling_energy.rs`, and
//! hull-bevy's `tests/plugin.rs`, which includes this file).

/// The mean amplitude of the first and of the last five half-cycles of `x`, and the number
/// of cycles between them.
pub fn amplitudes(x: &[f32]) -> (f32, f32, f32) {
    let mean = x.iter().sum::<f32>() / x.len() as f32;
    // Extremes between zero crossings of x − mean.
    let mut extremes = Vec::new();
    let mut current = 0.0f32;
    for w in x.windows(2) {
        let (a, b) = (w[0] - mean, w[1] - mean);
        if a.abs() > current.abs() {
            current = a;
        }
        if a != 0.0 && (a > 0.0) != (b > 0.0) {
            extremes.push(current.abs());
            current = 0.0;
        }
    }
    // The first half-cycle starts at the release, not at a crossing: drop it.
    let extremes = &extremes[1..];
    assert!(extremes.len() >= 20, "only {} half-cycles", extremes.len());
    let first = extremes[..5].iter().sum::<f32>() / 5.0;
    let last = extremes[extremes.len() - 5..].iter().sum::<f32>() / 5.0;
    (first, last, (extremes.len() - 5) as f32 / 2.0)
}
