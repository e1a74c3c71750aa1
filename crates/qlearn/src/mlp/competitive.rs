//! The competitive multilayer perceptron implementation of Q-learning (section 5, figure 31).

use serde::{Deserialize, Serialize};

use super::dense::{Dense, tanh_slope};
use crate::command::WheelCommand;
use crate::error::ConfigError;
use crate::exploration::Exploration;
use crate::learner::{Experience, Learner, Memory};
use crate::reward::Reward;
use crate::rng::{SplitRng, streams};
use crate::situation::{SENSORS, Situation};

/// Hidden neurones (figure 31's network: "only one hidden layer of 4 neurones").
pub const HIDDEN: usize = 4;

/// Output neurones: a forward and a backward ("agonist-antagonist") neurone per motor, in the
/// order [`LEFT_FORWARD`], [`LEFT_BACKWARD`], [`RIGHT_FORWARD`], [`RIGHT_BACKWARD`].
pub const OUTPUTS: usize = 4;

/// Output index of the left motor's forward neurone.
pub const LEFT_FORWARD: usize = 0;
/// Output index of the left motor's backward neurone.
pub const LEFT_BACKWARD: usize = 1;
/// Output index of the right motor's forward neurone.
pub const RIGHT_FORWARD: usize = 2;
/// Output index of the right motor's backward neurone.
pub const RIGHT_BACKWARD: usize = 3;

/// Speeds per motor and direction (section 5, step 2: "we use ten speeds per motor"): an output
/// of -1 codes speed 0, +1 speed 9, uniformly in between; speed `k` is `k` Khepera units.
pub const SPEEDS: u8 = 10;

/// Inputs of the hidden layer: the eight sensors and the constant 1 of the thresholds.
const HIDDEN_IN: usize = SENSORS + 1;
/// Inputs of the output layer: the hidden neurones and, directly, the eight sensors ("all input
/// neurones are connected to the hidden and output neurones").
const OUTPUT_IN: usize = HIDDEN + SENSORS;

/// The output value coding wheel speed `speed` (0..=9; larger speeds are taken as 9).
pub fn speed_value(speed: u8) -> f32 {
    let top = f32::from(SPEEDS - 1);
    -1.0 + 2.0 * f32::from(speed.min(SPEEDS - 1)) / top
}

/// The wheel speed (0..=9) an output value codes: the nearest of the ten coded values.
pub fn value_speed(value: f32) -> u8 {
    let top = f32::from(SPEEDS - 1);
    // `as` saturates and maps NaN to 0: a faulty output can only mean "stop".
    libm::roundf((value.clamp(-1.0, 1.0) + 1.0) * 0.5 * top) as u8
}

/// The parameters of [`CompetitiveMlp`]; the defaults are the paper's where it gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompetitiveConfig {
    /// Backpropagation learning rate. The paper does not give it; 0.2 (chosen so that the
    /// 500-iteration budget moves an output across the whole coding range a few times over).
    pub learning_rate: f32,
    /// Initial weights are uniform in `[-init_range, init_range)` (figure 31 step 1: "random
    /// initialisation"). Default 0.5: the nine-input hidden neurones start off saturation.
    pub init_range: f32,
    /// Noise added to the winning output (section 2.2's uniform, linearly decaying noise), in
    /// output units (the coding range [-1, 1] is 2 wide, one speed step 2/9). Default
    /// half-width 1.0 fading to zero over the paper's budget of 500 iterations.
    pub exploration: Exploration,
    /// Whether a positive reinforcement also trains the hidden layer through the selected
    /// neurones. Figure 31 says "only weights connected to the selected neurone are modified",
    /// step 4 that "backpropagation can occur": true (default) backpropagates the selected
    /// neurones' error into the hidden layer too; false modifies only the selected neurones'
    /// own incoming weights.
    pub positive_trains_hidden: bool,
}

impl CompetitiveConfig {
    /// Checks that the rate, range and width are finite numbers. The work of a step does not
    /// depend on them: the network's 84 connections are fixed.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::finite("learning_rate", self.learning_rate)?;
        ConfigError::finite("init_range", self.init_range)?;
        self.exploration.validate()
    }
}

impl Default for CompetitiveConfig {
    fn default() -> Self {
        Self {
            learning_rate: 0.2,
            init_range: 0.5,
            exploration: Exploration::new(1.0, CompetitiveMlp::BUDGET),
            positive_trains_hidden: true,
        }
    }
}

/// The activities of one forward pass, kept for backpropagation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Activations {
    /// The hidden layer's input: the sensors and the threshold's constant 1.
    pub hidden_in: [f32; HIDDEN_IN],
    /// The output layer's input: the hidden outputs, then the sensors.
    pub output_in: [f32; OUTPUT_IN],
    /// The four outputs, each in [-1, 1].
    pub output: [f32; OUTPUTS],
}

impl Activations {
    /// The hidden neurones' outputs.
    pub fn hidden(&self) -> [f32; HIDDEN] {
        core::array::from_fn(|h| self.output_in[h])
    }
}

/// The competitive multilayer perceptron of section 5 (figure 31).
///
/// Eight sensor inputs feed four tanh hidden neurones (each with a threshold) and, directly,
/// four tanh output neurones: a forward and a backward neurone per motor. The outputs have no
/// threshold: the paper counts 84 connections, `8·4 + 4` into the hidden layer and `4·4 + 8·4`
/// into the outputs, which leaves none for output thresholds.
///
/// Action (step 3): in each motor's pair the neurone of larger output wins; the winner's output
/// plus exploration noise codes the speed (0..9 units, see `speed_value`) and the winner's
/// direction its sign. Learning (figure 31 c), from the executed command:
/// - r = 0: nothing;
/// - r = +1: each motor's selected neurone (the one whose direction the executed speed has;
///   the greedy winner for speed 0) gets the executed speed's code as target, the other
///   neurone none;
/// - r = -1: each pair's outputs are exchanged as targets (`d1 = o2`, `d2 = o1`), and all
///   weights are modified.
///
/// Targets are reached by one backpropagation step on `E = ½ Σ (d − o)²` over the neurones that
/// have one.
///
/// Two consequences of the rule as the paper gives it: exploration changes only the winner's
/// speed, never the direction, so a direction changes only through learning; and repeated
/// punishments in one situation drive a pair's outputs together (the exchanged targets meet
/// half-way), where the error, and so the learning, vanishes ("the size of the error ...
/// depends on the certainty of the network").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompetitiveMlp {
    config: CompetitiveConfig,
    hidden: Dense<HIDDEN_IN, HIDDEN>,
    output: Dense<OUTPUT_IN, OUTPUTS>,
    exploration_rng: SplitRng,
    iterations: u32,
}

/// The weight gradients of one example.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gradients {
    /// `∂E/∂w` of the hidden layer, `[hidden][input]` (input 8 is the threshold).
    pub hidden: [[f32; HIDDEN_IN]; HIDDEN],
    /// `∂E/∂w` of the output layer, `[output][input]` (inputs: 4 hidden, then 8 sensors).
    pub output: [[f32; OUTPUT_IN]; OUTPUTS],
}

impl CompetitiveMlp {
    /// The paper's learning budget (figures 32, 33, 45): 500 iterations.
    pub const BUDGET: u32 = 500;

    /// Number of connections: 84 (figure 45).
    pub const CONNECTIONS: usize =
        Dense::<HIDDEN_IN, HIDDEN>::CONNECTIONS + Dense::<OUTPUT_IN, OUTPUTS>::CONNECTIONS;

    /// A network with random initial weights from `seed`'s INIT stream, exploring from its
    /// EXPLORATION stream.
    pub fn new(config: CompetitiveConfig, seed: u64) -> Self {
        let mut init = SplitRng::stream(seed, streams::INIT);
        let hidden = Dense::random(&mut init, config.init_range);
        let output = Dense::random(&mut init, config.init_range);
        Self::from_layers(config, hidden, output, seed)
    }

    /// A network with the given weights: `hidden[h]` = 8 sensor weights then the threshold,
    /// `output[o]` = 4 hidden weights then 8 sensor weights.
    pub fn from_layers(
        config: CompetitiveConfig,
        hidden: Dense<HIDDEN_IN, HIDDEN>,
        output: Dense<OUTPUT_IN, OUTPUTS>,
        seed: u64,
    ) -> Self {
        Self {
            config,
            hidden,
            output,
            exploration_rng: SplitRng::stream(seed, streams::EXPLORATION),
            iterations: 0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &CompetitiveConfig {
        &self.config
    }

    /// The hidden layer.
    pub fn hidden(&self) -> &Dense<HIDDEN_IN, HIDDEN> {
        &self.hidden
    }

    /// The output layer.
    pub fn output(&self) -> &Dense<OUTPUT_IN, OUTPUTS> {
        &self.output
    }

    /// Both layers, mutably (hand-built networks, gradient checks).
    pub fn layers_mut(
        &mut self,
    ) -> (
        &mut Dense<HIDDEN_IN, HIDDEN>,
        &mut Dense<OUTPUT_IN, OUTPUTS>,
    ) {
        (&mut self.hidden, &mut self.output)
    }

    /// The forward pass (propagation of activities) for `situation`.
    pub fn forward(&self, situation: &Situation) -> Activations {
        let mut hidden_in = [1.0; HIDDEN_IN];
        hidden_in[..SENSORS].copy_from_slice(situation);
        let hidden = self.hidden.tanh(&hidden_in);
        let mut output_in = [0.0; OUTPUT_IN];
        output_in[..HIDDEN].copy_from_slice(&hidden);
        output_in[HIDDEN..].copy_from_slice(situation);
        Activations {
            hidden_in,
            output_in,
            output: self.output.tanh(&output_in),
        }
    }

    /// `E = ½ Σ (d_o − o)²` over the outputs with a target (`None`: no error on that neurone).
    pub fn loss(&self, situation: &Situation, targets: &[Option<f32>; OUTPUTS]) -> f32 {
        let out = self.forward(situation).output;
        out.iter()
            .zip(targets)
            .filter_map(|(o, d)| d.map(|d| 0.5 * (d - o) * (d - o)))
            .sum()
    }

    /// The gradients of [`Self::loss`], by backpropagation.
    pub fn gradients(&self, acts: &Activations, targets: &[Option<f32>; OUTPUTS]) -> Gradients {
        let (out_delta, hidden_delta) = self.deltas(acts, targets);
        Gradients {
            hidden: Dense::<HIDDEN_IN, HIDDEN>::gradient(&acts.hidden_in, &hidden_delta),
            output: Dense::<OUTPUT_IN, OUTPUTS>::gradient(&acts.output_in, &out_delta),
        }
    }

    /// `∂E/∂net` of the outputs and of the hidden neurones.
    fn deltas(
        &self,
        acts: &Activations,
        targets: &[Option<f32>; OUTPUTS],
    ) -> ([f32; OUTPUTS], [f32; HIDDEN]) {
        let out_delta: [f32; OUTPUTS] = core::array::from_fn(|o| {
            let y = acts.output[o];
            targets[o].map_or(0.0, |d| (y - d) * tanh_slope(y))
        });
        let back = self.output.back(&out_delta);
        let hidden_delta = core::array::from_fn(|h| back[h] * tanh_slope(acts.output_in[h]));
        (out_delta, hidden_delta)
    }

    /// One backpropagation step toward `targets`; the hidden layer learns only if
    /// `train_hidden`.
    fn step(&mut self, acts: &Activations, targets: &[Option<f32>; OUTPUTS], train_hidden: bool) {
        // Both deltas come from the weights before the step, as backpropagation requires.
        let (out_delta, hidden_delta) = self.deltas(acts, targets);
        let rate = self.config.learning_rate;
        self.output.descend(&acts.output_in, &out_delta, rate);
        if train_hidden {
            self.hidden.descend(&acts.hidden_in, &hidden_delta, rate);
        }
    }

    /// The greedy competition of one motor: (forward neurone won, winner's output).
    fn compete(output: &[f32; OUTPUTS], forward: usize, backward: usize) -> (bool, f32) {
        let (f, b) = (output[forward], output[backward]);
        // Ties go forward: the task is to move forward when possible.
        if f >= b { (true, f) } else { (false, b) }
    }

    /// The signed wheel speed of a motor whose winner has output `value`.
    fn wheel(forward: bool, value: f32) -> i16 {
        let speed = i16::from(value_speed(value));
        if forward { speed } else { -speed }
    }
}

impl Learner for CompetitiveMlp {
    fn act(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        let out = self.forward(situation).output;
        let mut wheel = |forward: usize, backward: usize| {
            let (is_forward, mut value) = Self::compete(&out, forward, backward);
            if explore {
                value += self
                    .config
                    .exploration
                    .sample(&mut self.exploration_rng, self.iterations);
            }
            Self::wheel(is_forward, value)
        };
        let left = wheel(LEFT_FORWARD, LEFT_BACKWARD);
        let right = wheel(RIGHT_FORWARD, RIGHT_BACKWARD);
        WheelCommand::new(left, right)
    }

    fn learn(&mut self, experience: &Experience) -> u32 {
        self.iterations = self.iterations.saturating_add(1);
        let acts = self.forward(&experience.situation);
        let o = acts.output;
        match experience.reward {
            Reward::Zero => 0,
            Reward::Positive => {
                let mut targets = [None; OUTPUTS];
                for (speed, forward, backward) in [
                    (experience.action.left, LEFT_FORWARD, LEFT_BACKWARD),
                    (experience.action.right, RIGHT_FORWARD, RIGHT_BACKWARD),
                ] {
                    let selected = match speed {
                        s if s > 0 => forward,
                        s if s < 0 => backward,
                        _ if Self::compete(&o, forward, backward).0 => forward,
                        _ => backward,
                    };
                    let magnitude = u8::try_from(speed.unsigned_abs()).unwrap_or(u8::MAX);
                    targets[selected] = Some(speed_value(magnitude));
                }
                self.step(&acts, &targets, self.config.positive_trains_hidden);
                1
            }
            Reward::Negative => {
                let targets = [
                    Some(o[LEFT_BACKWARD]),
                    Some(o[LEFT_FORWARD]),
                    Some(o[RIGHT_BACKWARD]),
                    Some(o[RIGHT_FORWARD]),
                ];
                self.step(&acts, &targets, true);
                1
            }
        }
    }

    fn memory(&self) -> Memory {
        Memory::Connections(Self::CONNECTIONS as u32)
    }

    fn iterations(&self) -> u32 {
        self.iterations
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn net(seed: u64) -> CompetitiveMlp {
        CompetitiveMlp::new(CompetitiveConfig::default(), seed)
    }

    const S: Situation = [0.1, 0.8, 0.3, 0.0, 0.05, 0.6, 0.2, 0.9];

    /// A move from `S` by `action` that leaves the robot in `S`, reinforced `reward`.
    fn in_place(action: WheelCommand, reward: Reward) -> Experience {
        Experience {
            situation: S,
            action,
            reward,
            next: S,
        }
    }

    #[test]
    fn sizes() {
        assert_eq!(CompetitiveMlp::CONNECTIONS, 84);
        assert_eq!(net(1).memory(), Memory::Connections(84));
        // 84 weights, the config (4 + 8 + 1, padded), the exploration stream and the counter.
        assert_eq!(core::mem::size_of::<CompetitiveMlp>(), 84 * 4 + 16 + 16 + 8);
    }

    #[test]
    fn speed_coding_is_order_preserving() {
        assert_eq!(speed_value(0), -1.0);
        assert_eq!(speed_value(9), 1.0);
        assert!((speed_value(1) + 0.777_777_8).abs() < 1e-6); // the paper's "-0.8"
        for k in 0..SPEEDS {
            assert_eq!(value_speed(speed_value(k)), k);
        }
        assert_eq!(value_speed(5.0), 9);
        assert_eq!(value_speed(f32::NAN), 0);
    }

    #[test]
    fn forward_by_hand() {
        // Hidden neurone h sees only sensor h (weight 1) and a threshold of -0.5; output o sees
        // hidden neurone o (weight 2) and sensor o + 4 (weight -1).
        let mut hidden = [[0.0; HIDDEN_IN]; HIDDEN];
        let mut output = [[0.0; OUTPUT_IN]; OUTPUTS];
        for h in 0..HIDDEN {
            hidden[h][h] = 1.0;
            hidden[h][SENSORS] = -0.5;
            output[h][h] = 2.0;
            output[h][HIDDEN + h + 4] = -1.0;
        }
        let n = CompetitiveMlp::from_layers(
            CompetitiveConfig::default(),
            Dense::from_weights(hidden),
            Dense::from_weights(output),
            0,
        );
        let acts = n.forward(&S);
        for h in 0..HIDDEN {
            let hv = libm::tanhf(S[h] - 0.5);
            assert!((acts.hidden()[h] - hv).abs() < 1e-6);
            assert!((acts.output[h] - libm::tanhf(2.0 * hv - S[h + 4])).abs() < 1e-6);
        }
    }

    /// Central differences of the loss against backpropagation, every weight.
    fn check_gradients(n: &CompetitiveMlp, targets: &[Option<f32>; OUTPUTS]) {
        let g = n.gradients(&n.forward(&S), targets);
        let h = 1e-2;
        let tolerance = |fd: f32, bp: f32| (fd - bp).abs() <= 2e-3 + 2e-2 * bp.abs();
        // One layer: `bump(net, i, j, d)` moves its weight (i, j) by d, `grad(i, j)` is its
        // backpropagated gradient.
        let check_layer = |name: &str,
                           (rows, columns): (usize, usize),
                           bump: &dyn Fn(&mut CompetitiveMlp, usize, usize, f32),
                           grad: &dyn Fn(usize, usize) -> f32| {
            for i in 0..rows {
                for j in 0..columns {
                    let mut p = n.clone();
                    bump(&mut p, i, j, h);
                    let mut m = n.clone();
                    bump(&mut m, i, j, -h);
                    let fd = (p.loss(&S, targets) - m.loss(&S, targets)) / (2.0 * h);
                    assert!(
                        tolerance(fd, grad(i, j)),
                        "{name} {i} {j}: {fd} vs {}",
                        grad(i, j)
                    );
                }
            }
        };
        check_layer(
            "hidden",
            (HIDDEN, HIDDEN_IN),
            &|net, i, j, d| net.layers_mut().0.weights_mut()[i][j] += d,
            &|i, j| g.hidden[i][j],
        );
        check_layer(
            "output",
            (OUTPUTS, OUTPUT_IN),
            &|net, i, j, d| net.layers_mut().1.weights_mut()[i][j] += d,
            &|i, j| g.output[i][j],
        );
    }

    #[test]
    fn backpropagation_matches_finite_differences() {
        for seed in 0..4 {
            let n = net(seed);
            check_gradients(&n, &[Some(0.7), None, Some(-0.9), None]);
            check_gradients(&n, &[Some(0.2), Some(-0.3), Some(0.9), Some(1.0)]);
        }
    }

    #[test]
    fn deterministic_per_seed_and_greedy_is_a_function() {
        let mut a = net(7);
        let mut b = net(7);
        assert_eq!(a, b);
        assert_ne!(a, net(8));
        for _ in 0..20 {
            assert_eq!(a.act(&S, true), b.act(&S, true));
        }
        let greedy = a.act(&S, false);
        for _ in 0..10 {
            assert_eq!(a.act(&S, false), greedy);
        }
    }

    #[test]
    fn null_reinforcement_changes_nothing() {
        let mut n = net(3);
        let before = n.clone();
        let e = in_place(WheelCommand::new(4, -2), Reward::Zero);
        assert_eq!(n.learn(&e), 0);
        assert_eq!(n.hidden(), before.hidden());
        assert_eq!(n.output(), before.output());
        assert_eq!(n.iterations(), 1);
    }

    #[test]
    fn positive_reinforcement_touches_only_the_selected_neurones() {
        let mut n = net(4);
        let before = n.clone();
        let e = in_place(WheelCommand::new(7, -3), Reward::Positive);
        assert_eq!(n.learn(&e), 1);
        let w = n.output().weights();
        let w0 = before.output().weights();
        assert_ne!(w[LEFT_FORWARD], w0[LEFT_FORWARD]);
        assert_eq!(w[LEFT_BACKWARD], w0[LEFT_BACKWARD]);
        assert_eq!(w[RIGHT_FORWARD], w0[RIGHT_FORWARD]);
        assert_ne!(w[RIGHT_BACKWARD], w0[RIGHT_BACKWARD]);
        // The selected outputs moved toward the executed speeds' codes.
        let (o0, o1) = (before.forward(&S).output, n.forward(&S).output);
        assert!(
            (o1[LEFT_FORWARD] - speed_value(7)).abs() < (o0[LEFT_FORWARD] - speed_value(7)).abs()
        );
        assert!(
            (o1[RIGHT_BACKWARD] - speed_value(3)).abs()
                < (o0[RIGHT_BACKWARD] - speed_value(3)).abs()
        );
    }

    #[test]
    fn negative_reinforcement_exchanges_each_pair() {
        let mut n = net(5);
        let o0 = n.forward(&S).output;
        let e = in_place(n.act(&S, false), Reward::Negative);
        for _ in 0..200 {
            n.learn(&e);
        }
        // Repeated exchanges drive each pair's outputs toward each other: the network grows
        // uncertain of the punished choice.
        let o1 = n.forward(&S).output;
        for (f, b) in [
            (LEFT_FORWARD, LEFT_BACKWARD),
            (RIGHT_FORWARD, RIGHT_BACKWARD),
        ] {
            assert!((o1[f] - o1[b]).abs() < (o0[f] - o0[b]).abs());
        }
    }

    #[test]
    fn learns_a_rewarded_action() {
        // In this situation only "left wheel fast (7 or more), right wheel slow (3 or less)" is
        // rewarded, anything else gets 0. Exploration changes only the winner's speed, never its
        // direction, so every direction does; a seed whose start is too far for the noise to
        // ever hit the rewarded speeds learns nothing: most seeds must learn.
        let good = |c: WheelCommand| c.left.abs() >= 7 && c.right.abs() <= 3;
        let mut learned = 0;
        for seed in 0..6 {
            let mut n = net(seed);
            for _ in 0..CompetitiveMlp::BUDGET {
                let a = n.act(&S, true);
                let reward = if good(a) {
                    Reward::Positive
                } else {
                    Reward::Zero
                };
                n.learn(&in_place(a, reward));
            }
            learned += usize::from(good(n.act(&S, false)));
        }
        assert!(learned >= 5, "{learned} of 6 seeds");
    }
}
