//! The sensor record of a ring simulation, filled in blocks.

use nalgebra::DMatrix;

use super::sensors::SensorOperator;
use crate::integrate::State;

/// Sensor signals: `signals[i·sensors + s]` is sensor s at `t[i]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RingResponse {
    pub t: Vec<f64>,
    pub signals: Vec<f64>,
    pub sensors: usize,
}

impl RingResponse {
    pub fn signal(&self, s: usize) -> Vec<f64> {
        self.signals
            .iter()
            .skip(s)
            .step_by(self.sensors)
            .copied()
            .collect()
    }
}

/// Sensor readings in blocks: the modal states of [`BLOCK`] records are gathered and
/// multiplied by the sensors' modal rows at once (a matrix product instead of one
/// latency-bound dot product per sensor and step).
pub(crate) struct Recorder {
    groups: Vec<SensorGroup>,
    filled: usize,
    out: RingResponse,
}

const BLOCK: usize = 512;

/// The sensors reading one derivative (u, u̇ or ü).
struct SensorGroup {
    derivative: usize,
    /// Output column of each sensor.
    columns: Vec<usize>,
    /// Their modal rows (sensors × modes).
    rows: DMatrix<f64>,
    /// Gathered states (modes × BLOCK).
    states: DMatrix<f64>,
}

impl Recorder {
    /// `rows[s]` is sensor s as a row over the modal coordinates.
    pub(crate) fn new(rows_in: &[Vec<f64>], ops: &[SensorOperator], records: usize) -> Self {
        let m = rows_in.first().map_or(0, Vec::len);
        let mut groups = Vec::new();
        for d in 0..3 {
            let cols: Vec<usize> = (0..ops.len()).filter(|&s| ops[s].derivative == d).collect();
            if cols.is_empty() {
                continue;
            }
            let mut rows = DMatrix::zeros(cols.len(), m);
            for (i, &s) in cols.iter().enumerate() {
                rows.row_mut(i).copy_from_slice(&rows_in[s]);
            }
            groups.push(SensorGroup {
                derivative: d,
                columns: cols,
                rows,
                states: DMatrix::zeros(m, BLOCK),
            });
        }
        Self {
            groups,
            filled: 0,
            out: RingResponse {
                t: Vec::with_capacity(records),
                signals: Vec::with_capacity(records * ops.len()),
                sensors: ops.len(),
            },
        }
    }

    pub(crate) fn push(&mut self, st: &State) {
        self.out.t.push(st.t);
        for g in &mut self.groups {
            let x = [&st.u, &st.v, &st.a][g.derivative];
            g.states.set_column(self.filled, x);
        }
        self.filled += 1;
        if self.filled == BLOCK {
            self.flush();
        }
    }

    fn flush(&mut self) {
        let (b, s) = (self.filled, self.out.sensors);
        let start = self.out.signals.len();
        self.out.signals.resize(start + b * s, 0.0);
        for g in &self.groups {
            let readings = &g.rows * g.states.columns(0, b);
            for (i, &col) in g.columns.iter().enumerate() {
                for k in 0..b {
                    self.out.signals[start + k * s + col] = readings[(i, k)];
                }
            }
        }
        self.filled = 0;
    }

    pub(crate) fn finish(mut self) -> RingResponse {
        self.flush();
        self.out
    }
}
