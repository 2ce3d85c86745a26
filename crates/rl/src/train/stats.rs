//! Episode statistics of a training run (SB3's `ep_info_buffer`): each copy's running return
//! and length, and the returns, lengths and successes of the last 100 finished episodes, whose
//! means the logged rows report.

use std::collections::VecDeque;

/// The window of SB3's `rollout/*` means.
const WINDOW: usize = 100;

/// Running and finished episodes' figures.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EpisodeStats {
    /// Episodes finished (all copies).
    pub episodes: u64,
    /// Returns of the last 100 finished episodes.
    pub rewards: VecDeque<f64>,
    /// Lengths of the last 100 finished episodes.
    pub lengths: VecDeque<f64>,
    /// `is_success` of the last 100 finished episodes.
    pub successes: VecDeque<bool>,
    /// Return so far of each copy's running episode.
    pub running_returns: Vec<f64>,
    /// Length so far of each copy's running episode.
    pub running_lengths: Vec<u64>,
}

impl EpisodeStats {
    /// No episode yet, `num_envs` copies running.
    pub fn new(num_envs: usize) -> Self {
        Self {
            running_returns: vec![0.0; num_envs],
            running_lengths: vec![0; num_envs],
            ..Self::default()
        }
    }

    /// Adds copy `i`'s step reward; when the step ended its episode (`done`), moves the
    /// episode into the window (with `success`), starts the copy's next one and returns true.
    pub fn step(&mut self, i: usize, reward: f32, done: bool, success: bool) -> bool {
        self.running_returns[i] += f64::from(reward);
        self.running_lengths[i] += 1;
        if !done {
            return false;
        }
        self.episodes += 1;
        push_window(&mut self.rewards, self.running_returns[i]);
        push_window(&mut self.lengths, self.running_lengths[i] as f64);
        push_window(&mut self.successes, success);
        self.running_returns[i] = 0.0;
        self.running_lengths[i] = 0;
        true
    }

    /// Every running episode starts over (new episodes after a reset).
    pub fn restart_running(&mut self) {
        self.running_returns.iter_mut().for_each(|r| *r = 0.0);
        self.running_lengths.iter_mut().for_each(|l| *l = 0);
    }

    /// Means over the window: return, length and success rate (0 with no episode yet).
    pub fn means(&self) -> (f64, f64, f64) {
        let n = self.rewards.len().max(1) as f64;
        (
            self.rewards.iter().sum::<f64>() / n,
            self.lengths.iter().sum::<f64>() / n,
            self.successes.iter().filter(|&&b| b).count() as f64 / n,
        )
    }
}

/// Appends `v`, keeping the newest [`WINDOW`] values.
fn push_window<T>(q: &mut VecDeque<T>, v: T) {
    q.push_back(v);
    if q.len() > WINDOW {
        q.pop_front();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_keeps_the_last_hundred_episodes_of_every_copy() {
        let mut s = EpisodeStats::new(2);
        // Copy 0: episodes of 2 steps with reward −1 each; copy 1: of 3 steps, successful.
        for t in 0..600 {
            s.step(0, -1.0, t % 2 == 1, false);
            s.step(1, -0.5, t % 3 == 2, true);
        }
        assert_eq!(s.episodes, 300 + 200);
        assert_eq!(s.rewards.len(), 100);
        // The last 100 finished: interleaved 3:2 (0, 1, 0, 0, 1, …), every value exact.
        let (rew, len, sr) = s.means();
        let zeros = s.lengths.iter().filter(|&&l| l == 2.0).count() as f64;
        assert_eq!(
            zeros + s.lengths.iter().filter(|&&l| l == 3.0).count() as f64,
            100.0
        );
        assert!((rew - (zeros * -2.0 + (100.0 - zeros) * -1.5) / 100.0).abs() < 1e-12);
        assert!((len - (zeros * 2.0 + (100.0 - zeros) * 3.0) / 100.0).abs() < 1e-12);
        assert!((sr - (100.0 - zeros) / 100.0).abs() < 1e-12);
        assert_eq!(s.running_lengths, [0, 0]);
        assert_eq!(EpisodeStats::new(1).means(), (0.0, 0.0, 0.0));
    }
}
