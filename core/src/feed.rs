//! The link between a simulated (or reference) world and the sensor models that read it.

use crate::handoff::Subscriber;
use crate::msg::ContactState;

/// The physical contact state stream a sensor model turns into readings.
///
/// A world (the simulator, a replay of a recorded session) publishes
/// [`ContactState`]s; the host puts the subscribing end into the pipeline's
/// [`crate::Resources`], and a simulated [`crate::TactileSensor`] takes it in
/// `start`. Sensor crates depend only on this type, never on the simulator.
pub struct ContactFeed {
    /// Newest contact state, published by the world every physics step.
    pub contacts: Subscriber<ContactState>,
    /// Seed for the sensor model's noise stream, derived from the trial seed,
    /// so the same seed gives the same readings.
    pub noise_seed: u64,
}

impl ContactFeed {
    /// Take the feed from a stage's start context; without one (no simulated world
    /// attached) the standard [`crate::ErrorKind::MissingResource`] error.
    pub fn take_from(ctx: &mut crate::StartContext<'_>) -> Result<Self, crate::StageError> {
        ctx.resources
            .take::<ContactFeed>()
            .ok_or(crate::StageError::new(
                crate::ErrorKind::MissingResource,
                "no simulated world is attached (run this pipeline with `gentlegrip run`)",
            ))
    }
}

/// Samples a [`ContactFeed`] at a sensor's own rate: the shared clockwork of
/// every simulated sensor model.
///
/// [`FeedSampler::sample`] returns the newest contact state when a sample is
/// due at `now` (the sample instants are the multiples of the period), else
/// `None`. Real-time safe.
///
/// A pipeline reads its sensor once per control tick, which may be slower than
/// the sensor's rate; [`FeedSample::instants`] says how many of the sensor's
/// sample instants have passed since the previous sample, so a model that filters
/// at its own rate (a low-pass designed for 333 Hz) can step its filter that many
/// times instead of once per tick.
pub struct FeedSampler {
    feed: Subscriber<ContactState>,
    period: crate::Time,
    next_sample: crate::Time,
    sequence: u64,
    last_instant: Option<u64>,
}

/// One due sample of the feed.
pub struct FeedSample<'a> {
    /// The contact state.
    pub state: &'a ContactState,
    /// When the state held (the world's stamp).
    pub stamp: crate::Time,
    /// The sample's sequence number, from 0.
    pub sequence: u64,
    /// How many of the sensor's sample instants passed since the previous sample
    /// (1 when read at the sensor's rate or on the first sample; more when read
    /// slower). The world's newest state stands for all of them.
    pub instants: u64,
}

impl FeedSampler {
    /// Sample `feed` at `rate_hz`.
    pub fn new(feed: Subscriber<ContactState>, rate_hz: f64) -> Self {
        FeedSampler {
            feed,
            period: crate::Time::period_of_hz(rate_hz),
            next_sample: crate::Time::ZERO,
            sequence: 0,
            last_instant: None,
        }
    }

    /// The sampling period.
    pub fn period(&self) -> crate::Time {
        self.period
    }

    /// The newest state if a sample is due at `now`.
    pub fn sample(&mut self, now: crate::Time) -> Option<FeedSample<'_>> {
        if now < self.next_sample {
            return None;
        }
        let p = self.period.as_nanos().max(1);
        let instant = now.as_nanos() / p;
        self.next_sample = crate::Time::from_nanos((instant + 1).saturating_mul(p));
        let instants = self
            .last_instant
            .map_or(1, |last| instant.saturating_sub(last).max(1));
        self.last_instant = Some(instant);
        let sequence = self.sequence;
        self.sequence += 1;
        let latest = self.feed.latest(now);
        Some(FeedSample {
            state: &latest.item.value,
            stamp: latest.item.stamp,
            sequence,
            instants,
        })
    }
}

/// Start a simulated `sensor` on a fresh contact feed of `fingers` fingers and
/// return the feed's publishing end: drive a sensor model without a world
/// (tests, calibration rigs, replays).
pub fn attach_feed(
    sensor: &mut dyn crate::TactileSensor,
    fingers: usize,
    noise_seed: u64,
) -> Result<crate::handoff::Publisher<ContactState>, crate::StageError> {
    use crate::spec::{CommandMode, GripperSpec};
    let (tx, rx) = crate::handoff::handoff(ContactState::new(fingers));
    let mut resources = crate::Resources::new().with(ContactFeed {
        contacts: rx,
        noise_seed,
    });
    let spec = sensor.spec();
    let gripper = GripperSpec {
        model: "none".into(),
        fingers,
        command_mode: CommandMode::ForceN,
        command_min: 0.0,
        command_max: 0.0,
        max_command_rate_hz: 1.0,
        has_wrist: false,
        wrist_limit_rad: 0.0,
        force_limit: crate::spec::ForceLimit::Device { rate_hz: 1.0 },
    };
    let mut ctx = crate::StartContext {
        sensor: &spec,
        gripper: &gripper,
        control_period: crate::Time::from_millis(20),
        resources: &mut resources,
    };
    sensor.start(&mut ctx)?;
    Ok(tx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Time;
    use crate::handoff::handoff;

    #[test]
    fn samples_at_its_own_rate() {
        let (mut tx, rx) = handoff(ContactState::new(1));
        let mut s = FeedSampler::new(rx, 100.0);
        let mut due = 0;
        for ms in 0..100 {
            tx.publish(Time::from_millis(ms), ContactState::new(1));
            if s.sample(Time::from_millis(ms)).is_some() {
                due += 1;
            }
        }
        assert_eq!(due, 10, "100 Hz over 100 ms");
    }

    #[test]
    fn counts_the_instants_a_slow_reader_missed() {
        let (mut tx, rx) = handoff(ContactState::new(1));
        // 333 Hz read at 50 Hz: 6 or 7 sensor instants per 20 ms tick, 333 per second.
        let mut s = FeedSampler::new(rx, 333.0);
        let mut total = 0;
        let mut per_tick = Vec::new();
        for tick in 0..=50 {
            let now = Time::from_millis(20 * tick);
            tx.publish(now, ContactState::new(1));
            let sample = s
                .sample(now)
                .expect("a 50 Hz reader always finds a due sample");
            per_tick.push(sample.instants);
            if tick > 0 {
                total += sample.instants;
            }
        }
        assert_eq!(per_tick[0], 1, "the first sample stands for one instant");
        assert!(
            per_tick[1..].iter().all(|&k| k == 6 || k == 7),
            "{per_tick:?}"
        );
        assert_eq!(total, 333, "one second at 333 Hz");
    }
}
