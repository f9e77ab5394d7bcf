//! Small pieces of the reports' text shared by every table.

/// A mean ± sd pair as text with `digits` decimals, or "–" when the mean is not a
/// number (no trial gave a value): the one way every table prints one.
pub fn pm(v: (f64, f64), digits: usize) -> String {
    if v.0.is_finite() {
        format!("{:.*}±{:.*}", digits, v.0, digits, v.1)
    } else {
        "–".to_string()
    }
}

/// A number with `digits` decimals, or "–" when it is not a number (no value).
pub fn num(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

/// A share 0–1 as a whole percentage ("37%"), or "–" when it is not a number.
pub fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{:.0}%", 100.0 * v)
    } else {
        "–".into()
    }
}

/// A detector's score against the true stick→slip transitions as one line:
/// precision, recall, mean delay and the episode counts behind them.
pub fn slip_score(score: &gentlegrip_sim::SlipScore) -> String {
    let pct = |v: f64| {
        if v.is_finite() {
            format!("{:.0} %", 100.0 * v)
        } else {
            "–".to_string()
        }
    };
    let delay = score.mean_delay_s();
    format!(
        "precision {} ({}/{} flag episodes), recall {} ({}/{} true slips), delay {}",
        pct(score.precision()),
        score.true_flag_episodes,
        score.flag_episodes,
        pct(score.recall()),
        score.detected_episodes,
        score.true_episodes,
        if delay.is_finite() {
            format!("{:.0} ms", 1e3 * delay)
        } else {
            "–".to_string()
        }
    )
}

/// The first contact's mean force peak against the level it settles to, as text:
/// "peak 2.13 N, settled 1.05 N (+103 %)".
pub fn first_contact(peak_n: f64, settled_n: f64) -> String {
    if !(peak_n.is_finite() && settled_n.is_finite()) {
        return "–".to_string();
    }
    let over = if settled_n > 0.0 {
        format!(" ({:+.0} %)", 100.0 * (peak_n / settled_n - 1.0))
    } else {
        String::new()
    };
    format!("peak {peak_n:.2} N, settled {settled_n:.2} N{over}")
}
