//! One verdict on the RRW for a record: a correlation of rate random walks means something
//! only where each channel's own noise analysis resolves its RRW. The Allan-covariance fit
//! AC(τ) = R/τ + Qτ/3 has no flicker, Gauss–Markov or ramp term, so on a real sensor it can
//! call a Q "resolved" that the channel's five-term identification rejects (the ADIS16405
//! log: ρ = 0.24 ± 0.08 "resolved" while identify finds no RRW in any axis).

use crate::analysis::identify::Term;
use crate::analysis::summary::ChannelSummary;

use super::Estimate;

/// Marks `est` not resolved, with the reason, when some channel's summary (in record order,
/// named by `names`) resolves no RRW; an estimate already not resolved keeps its own reason.
pub(crate) fn require_channel_rrw<'a>(
    est: &mut Estimate,
    names: &[String],
    summaries: impl IntoIterator<Item = &'a ChannelSummary>,
) {
    if !est.resolved {
        return;
    }
    let unresolved = names
        .iter()
        .zip(summaries)
        .find(|(_, s)| s.best.get(Term::RateRandomWalk).is_none());
    if let Some((name, s)) = unresolved {
        let why = s
            .best
            .unresolved()
            .find(|u| u.term == Term::RateRandomWalk)
            .map_or_else(
                || "rate random walk: not resolved".to_string(),
                |u| u.to_string(),
            );
        est.resolved = false;
        est.unresolved_reason = Some(format!(
            "{name}'s own noise analysis resolves no RRW ({why}), so a correlation of RRWs is not an answer this record can give"
        ));
    }
}
