//! Self-energy (section 3.3): locomotion loss, rewards and punishments,
//! eqs (3)–(7). Energies are in the paper's energy units; one step is one
//! unit of time T.

use crate::config::CaReward;

/// Eq (3), the energy lost to locomotion over `t` steps:
///
/// ```text
/// E_loss = −ΔE_loss × T
/// ```
pub fn locomotion_loss(delta_e_loss: f64, t: f64) -> f64 {
    -delta_e_loss * t
}

/// The shape shared by eqs (4) and (6): a reward of `cap`, or whatever is
/// left below E_max if that is less: `E_max − E_now` when `E_now + cap > E_max`.
/// Never negative: an agent already at or above E_max (which a band reward
/// of eq (5) earlier in the same step can cause) gets nothing.
fn capped_reward(e_now: f64, cap: f64, e_max: f64) -> f64 {
    if e_now + cap > e_max {
        (e_max - e_now).max(0.0)
    } else {
        cap
    }
}

/// Eq (4), the reward for reaching a food point:
///
/// ```text
/// E_tr = +E_max − E_now   (E_now + E_reumax > E_max)
///      = +E_reumax        (E_now + E_reumax ≤ E_max)
/// ```
pub fn target_reaching_reward(e_now: f64, e_reumax: f64, e_max: f64) -> f64 {
    capped_reward(e_now, e_reumax, e_max)
}

/// Eq (5), the punishment (or reward) for collision avoidance, given the
/// distance D_r to the nearest agent and the dangerous radius D_c:
///
/// ```text
/// E_ca = −G_p × E_max × (D_c − D_r) / D_c   [D_c > D_r: punishment]
///                                           [D_c < D_r < 2·D_c: reward]
/// ```
///
/// Negative inside D_c, positive in the band D_c < D_r < 2·D_c, zero beyond.
/// `mode` says when the band pays (see [`CaReward`]); `escaped` is whether
/// the nearest agent was inside D_c the step before.
pub fn collision_avoidance_energy(
    g_p: f64,
    e_max: f64,
    d_c: f64,
    d_r: f64,
    mode: CaReward,
    escaped: bool,
) -> f64 {
    let value = -g_p * e_max * (d_c - d_r) / d_c;
    if d_r < d_c {
        return value;
    }
    let in_band = d_r > d_c && d_r < 2.0 * d_c;
    let pays = match mode {
        CaReward::Band => true,
        CaReward::OnEscape => escaped,
        CaReward::None => false,
    };
    if in_band && pays { value } else { 0.0 }
}

/// Eq (6), the reward for map creation:
///
/// ```text
/// E_sp = +E_max − E_now   (E_now + E_spmax > E_max)
///      = +E_spmax         (E_now + E_spmax ≤ E_max)
/// ```
pub fn map_creation_reward(e_now: f64, e_spmax: f64, e_max: f64) -> f64 {
    capped_reward(e_now, e_spmax, e_max)
}

/// Eq (7), the total self-energy after this step:
///
/// ```text
/// E_all = E_o + E_loss + E_tr + E_ca + E_sp
/// ```
pub fn total_energy(e_o: f64, e_loss: f64, e_tr: f64, e_ca: f64, e_sp: f64) -> f64 {
    e_o + e_loss + e_tr + e_ca + e_sp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq3() {
        assert_eq!(locomotion_loss(0.5, 1.0), -0.5);
        assert_eq!(locomotion_loss(0.25, 4.0), -1.0);
    }

    #[test]
    fn eq4_and_eq6_cap_at_e_max() {
        assert_eq!(target_reaching_reward(100.0, 50.0, 200.0), 50.0);
        assert_eq!(target_reaching_reward(150.0, 50.0, 200.0), 50.0);
        assert_eq!(target_reaching_reward(170.0, 50.0, 200.0), 30.0);
        assert_eq!(map_creation_reward(199.0, 2.0, 200.0), 1.0);
        assert_eq!(map_creation_reward(10.0, 2.0, 200.0), 2.0);
        assert_eq!(
            map_creation_reward(200.8, 2.0, 200.0),
            0.0,
            "above E_max: nothing, never negative"
        );
    }

    #[test]
    fn eq5_signs_and_values() {
        // D_c = 3, D_r = 1.5: −0.005·200·1.5/3 = −0.5.
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 1.5, CaReward::Band, false),
            -0.5
        );
        // D_r = 4.5 in the band: +0.005·200·1.5/3 = +0.5.
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 4.5, CaReward::Band, false),
            0.5
        );
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 6.5, CaReward::Band, false),
            0.0
        );
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 4.5, CaReward::OnEscape, false),
            0.0
        );
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 4.5, CaReward::OnEscape, true),
            0.5
        );
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 4.5, CaReward::None, true),
            0.0
        );
        assert_eq!(
            collision_avoidance_energy(0.005, 200.0, 3.0, 1.5, CaReward::None, false),
            -0.5
        );
    }

    #[test]
    fn eq7() {
        assert_eq!(total_energy(100.0, -0.5, 50.0, -0.5, 2.0), 151.0);
    }
}
