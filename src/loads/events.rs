//! Events: the instants of a time-domain run at which load cases are built.
//!
//! An [`EventSpec`] asks for the maximum or the minimum of a [`Quantity`] over the run,
//! or for an explicit time. [`select_events`] takes the specifications in order; each
//! extreme is the largest (smallest) sample at or after [`EventOptions::after_s`] that
//! is at least [`EventOptions::min_spacing_s`] away from every extreme already chosen
//! (explicit times are always taken and do not count for the spacing: an instant the
//! user asks for does not take an extreme's place), so that the maximum of
//! the vertical bending moment and the maximum of the heave force do not yield the same
//! instant twice. `count` > 1 takes that many extremes of one quantity, each spaced from
//! the others.
//!
//! ## Quantities
//!
//! - `VerticalBendingMoment` / `VerticalShearForce { x_fraction }`: the sectional
//!   `vertical_bending_nm` / `shear_z_n` ([`super::sections`]) at the station at that
//!   fraction of the hull's length, of the balanced event case that
//!   [`super::hydro_case::event_load_case`] builds at each sample (so the selected
//!   value is exactly the one of the event's load case). Cost: one load case per
//!   sample (every `stride`-th; the extreme is then refined over the samples between).
//! - `HeaveForce`, `PitchMoment`: the hydrodynamic force (diffraction + Froude–Krylov +
//!   hydrostatic + radiation of the simulation) along body z and about body y (N, N·m).
//! - `RelativeMotion { point_model }`: the incident-wave elevation above the point's
//!   instantaneous earth position minus the point's height, `η(x, y, t) − z` (m; positive:
//!   the point is under the wave surface).
//! - `Motion { dof }`: a motion of the CG (m, rad; 0 = surge … 5 = yaw).
//!
//! Specifications parse from text ([`EventSpec::parse`]): `max:vbm@0.5`,
//! `min:shear@0.25`, `max:heave`, `min:pitch`, `max:relmotion@X,Y,Z`, `max:motion@2`,
//! `time:120.5`, and a count as `max:vbm@0.5*3`.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use super::LoadsError;
use super::hydro_case::{EventContext, event_load_case};
use super::sections::{sectional_loads, stations_at};
use crate::timedomain::TimeSeries;
use crate::timedomain::frames::rotation;

/// What an extreme is taken of (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// Vertical bending moment (N·m, positive hogging) at a fraction of the length.
    VerticalBendingMoment {
        /// Station as a fraction of the hull's length from its aft end.
        x_fraction: f64,
    },
    /// Vertical shear force (N) at a fraction of the length.
    VerticalShearForce {
        /// Station as a fraction of the hull's length from its aft end.
        x_fraction: f64,
    },
    /// Hydrodynamic heave force (N, body z).
    HeaveForce,
    /// Hydrodynamic pitch moment about the CG (N·m, body y).
    PitchMoment,
    /// Relative motion at a point of the ship (m).
    RelativeMotion {
        /// The point (m, model frame).
        point_model: [f64; 3],
    },
    /// A CG motion (m or rad).
    Motion {
        /// 0 = surge … 5 = yaw.
        dof: usize,
    },
}

impl Quantity {
    /// Whether the history needs an [`EventContext`].
    pub fn needs_context(&self) -> bool {
        matches!(
            self,
            Quantity::VerticalBendingMoment { .. }
                | Quantity::VerticalShearForce { .. }
                | Quantity::RelativeMotion { .. }
        )
    }

    /// Whether each value builds a whole load case (the sectional loads): the costly
    /// quantities, searched coarsely first ([`EventOptions::stride`]).
    pub fn is_sectional(&self) -> bool {
        matches!(
            self,
            Quantity::VerticalBendingMoment { .. } | Quantity::VerticalShearForce { .. }
        )
    }

    /// A short label, e.g. `vbm@0.5`.
    pub fn label(&self) -> String {
        match self {
            Quantity::VerticalBendingMoment { x_fraction } => format!("vbm@{x_fraction}"),
            Quantity::VerticalShearForce { x_fraction } => format!("shear@{x_fraction}"),
            Quantity::HeaveForce => "heave".into(),
            Quantity::PitchMoment => "pitch".into(),
            Quantity::RelativeMotion { point_model: p } => {
                format!("relmotion@{},{},{}", p[0], p[1], p[2])
            }
            Quantity::Motion { dof } => format!("motion@{dof}"),
        }
    }
}

/// One event request.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EventSpec {
    /// The `count` largest values of the quantity, spaced.
    Max {
        /// The quantity.
        quantity: Quantity,
        /// How many (≥ 1).
        count: usize,
    },
    /// The `count` smallest values, spaced.
    Min {
        /// The quantity.
        quantity: Quantity,
        /// How many (≥ 1).
        count: usize,
    },
    /// The sample nearest to this time (s).
    Time(f64),
}

impl EventSpec {
    /// Parses `max:Q`, `min:Q`, `max:Q*N` or `time:T` (module docs).
    pub fn parse(text: &str) -> Result<EventSpec, LoadsError> {
        let bad = |why: &str| LoadsError::Event(format!("{text:?}: {why}"));
        let t = text.trim();
        let (kind, rest) = t
            .split_once(':')
            .ok_or_else(|| bad("expected max:…, min:… or time:…"))?;
        let num = |s: &str, what: &str| -> Result<f64, LoadsError> {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("{what} is not a number")))
        };
        if kind.eq_ignore_ascii_case("time") {
            return Ok(EventSpec::Time(num(rest, "the time")?));
        }
        let (q, count) = match rest.split_once('*') {
            Some((q, n)) => (
                q,
                n.trim()
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n >= 1)
                    .ok_or_else(|| bad("the count after * must be a positive integer"))?,
            ),
            None => (rest, 1),
        };
        let (name, arg) = match q.split_once('@') {
            Some((n, a)) => (n.trim().to_ascii_lowercase(), Some(a)),
            None => (q.trim().to_ascii_lowercase(), None),
        };
        let need = |a: Option<&'_ str>| -> Result<String, LoadsError> {
            a.map(str::to_string)
                .ok_or_else(|| bad(&format!("{name} needs @…")))
        };
        let quantity = match name.as_str() {
            "vbm" => Quantity::VerticalBendingMoment {
                x_fraction: num(&need(arg)?, "the station fraction")?,
            },
            "shear" | "vsf" => Quantity::VerticalShearForce {
                x_fraction: num(&need(arg)?, "the station fraction")?,
            },
            "heave" => Quantity::HeaveForce,
            "pitch" => Quantity::PitchMoment,
            "relmotion" => {
                let a = need(arg)?;
                let v: Vec<&str> = a.split(',').collect();
                if v.len() != 3 {
                    return Err(bad("relmotion@X,Y,Z needs three coordinates"));
                }
                Quantity::RelativeMotion {
                    point_model: [num(v[0], "X")?, num(v[1], "Y")?, num(v[2], "Z")?],
                }
            }
            "motion" => {
                let d = num(&need(arg)?, "the dof")?;
                if !(0.0..=5.0).contains(&d) || d.fract() != 0.0 {
                    return Err(bad("motion@DOF takes 0 (surge) … 5 (yaw)"));
                }
                Quantity::Motion { dof: d as usize }
            }
            _ => {
                return Err(bad(
                    "unknown quantity (vbm, shear, heave, pitch, relmotion, motion)",
                ));
            }
        };
        Ok(match kind.to_ascii_lowercase().as_str() {
            "max" => EventSpec::Max { quantity, count },
            "min" => EventSpec::Min { quantity, count },
            _ => return Err(bad("expected max:…, min:… or time:…")),
        })
    }
}

impl std::fmt::Display for EventSpec {
    /// The text [`EventSpec::parse`] reads back: `max:vbm@0.5`, `min:heave*3`, `time:120`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (kind, quantity, count) = match self {
            EventSpec::Time(t) => return write!(f, "time:{t}"),
            EventSpec::Max { quantity, count } => ("max", quantity, *count),
            EventSpec::Min { quantity, count } => ("min", quantity, *count),
        };
        write!(f, "{kind}:{}", quantity.label())?;
        if count != 1 {
            write!(f, "*{count}")?;
        }
        Ok(())
    }
}

/// Options of [`select_events`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventOptions {
    /// Least time between two events (s), ≥ 0.
    pub min_spacing_s: f64,
    /// Extremes are searched from this time on (s): skip the ramp and the start of the
    /// radiation memory.
    pub after_s: f64,
    /// Sectional quantities are evaluated every `stride` samples (≥ 1), then at every
    /// sample around the best `4 × count` of those (an extreme narrower than the stride
    /// between two coarse samples that both rank lower can be missed; 1 is exact).
    /// Other quantities use every sample.
    pub stride: usize,
}

impl Default for EventOptions {
    fn default() -> Self {
        Self {
            min_spacing_s: 5.0,
            after_s: 0.0,
            stride: 1,
        }
    }
}

/// A selected instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Sample index in the time series.
    pub index: usize,
    /// Its time (s).
    pub time_s: f64,
    /// `max:vbm@0.5`, `time:120`, ...
    pub label: String,
    /// The quantity's value there (SI), `None` for explicit times.
    pub value: Option<f64>,
}

/// The value of a sectional quantity at one sample.
fn sectional_value(
    ctx: &EventContext,
    series: &TimeSeries,
    i: usize,
    x: f64,
    shear: bool,
) -> Result<f64, LoadsError> {
    let (case, _) = event_load_case(ctx, series, i, 1, "history")?;
    let cg = ctx.mass.properties().cg_model;
    let s = sectional_loads(ctx.model, ctx.mass, &case, &[x], [cg.y, cg.z])?;
    Ok(if shear {
        s[0].shear_z_n
    } else {
        s[0].vertical_bending_nm
    })
}

/// The history of `quantity` at the samples `indices` of `series`. `ctx` is needed for
/// the sectional quantities and the relative motion.
pub fn quantity_history(
    series: &TimeSeries,
    quantity: &Quantity,
    indices: &[usize],
    ctx: Option<&EventContext>,
) -> Result<Vec<f64>, LoadsError> {
    quantity_history_ticking(series, quantity, indices, ctx, &|| {})
}

/// [`quantity_history`], calling `tick` after each whole case a sectional quantity builds.
fn quantity_history_ticking(
    series: &TimeSeries,
    quantity: &Quantity,
    indices: &[usize],
    ctx: Option<&EventContext>,
    tick: &(dyn Fn() + Sync),
) -> Result<Vec<f64>, LoadsError> {
    let need = || {
        ctx.ok_or_else(|| {
            LoadsError::Event(format!(
                "{} needs the model, hull and sea (an event context)",
                quantity.label()
            ))
        })
    };
    let n = series.samples.len();
    if let Some(&i) = indices.iter().find(|&&i| i >= n) {
        return Err(LoadsError::Event(format!(
            "sample {i} is beyond the time series ({n} samples)"
        )));
    }
    let hydro = |s: &crate::timedomain::Sample, d: usize| {
        let f = &s.forces;
        f.diffraction[d] + f.froude_krylov[d] + f.hydrostatic[d] + f.radiation[d]
    };
    match *quantity {
        Quantity::HeaveForce => Ok(indices
            .iter()
            .map(|&i| hydro(&series.samples[i], 2))
            .collect()),
        Quantity::PitchMoment => Ok(indices
            .iter()
            .map(|&i| hydro(&series.samples[i], 4))
            .collect()),
        Quantity::Motion { dof } => {
            if dof > 5 {
                return Err(LoadsError::Event(format!("motion dof {dof} is not 0 … 5")));
            }
            Ok(indices
                .iter()
                .map(|&i| series.samples[i].motion[dof])
                .collect())
        }
        Quantity::RelativeMotion { point_model } => {
            let ctx = need()?;
            let cg = ctx.mass.properties().cg_model;
            let r0 = ctx.pose.rotation();
            let rest = ctx.pose.to_earth(&cg);
            let p = Point3::from(point_model);
            Ok(indices
                .iter()
                .map(|&i| {
                    let s = &series.samples[i];
                    let r = rotation(&Vector3::new(s.motion[3], s.motion[4], s.motion[5]));
                    let x = rest
                        + Vector3::new(s.motion[0], s.motion[1], s.motion[2])
                        + r * (r0 * (p - cg));
                    let eta = ctx
                        .field
                        .elevation(&[nalgebra::Point2::new(x.x, x.y)], s.t_s)[0];
                    eta - x.z
                })
                .collect())
        }
        Quantity::VerticalBendingMoment { x_fraction }
        | Quantity::VerticalShearForce { x_fraction } => {
            let ctx = need()?;
            let x = stations_at(ctx.hull, &[x_fraction])?[0];
            let shear = matches!(quantity, Quantity::VerticalShearForce { .. });
            // one whole case per sample: the samples side by side
            indices
                .par_iter()
                .map(|&i| {
                    let v = sectional_value(ctx, series, i, x, shear);
                    tick();
                    v
                })
                .collect()
        }
    }
}

/// The events of `specs` in `series` (module docs); `ctx` for the quantities that need
/// it ([`Quantity::needs_context`]). Events come in the order of the specifications; a
/// specification that finds no sample far enough from the others yields fewer events.
pub fn select_events(
    series: &TimeSeries,
    specs: &[EventSpec],
    options: &EventOptions,
    ctx: Option<&EventContext>,
) -> Result<Vec<Event>, LoadsError> {
    select_events_with_progress(series, specs, options, ctx, &|_, _| {})
}

/// [`select_events`] reporting its progress: `progress(done, planned)` after each whole
/// case a sectional quantity builds (the costly part of the search: one case per
/// sample searched), `planned` the cases asked for so far (it grows when the search
/// refines around its best candidates).
pub fn select_events_with_progress(
    series: &TimeSeries,
    specs: &[EventSpec],
    options: &EventOptions,
    ctx: Option<&EventContext>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Event>, LoadsError> {
    let n = series.samples.len();
    if n == 0 {
        return Err(LoadsError::Event("the time series is empty".into()));
    }
    if !(options.min_spacing_s >= 0.0 && options.after_s.is_finite()) {
        return Err(LoadsError::Event(format!(
            "spacing {} s must be ≥ 0 and the start {} s finite",
            options.min_spacing_s, options.after_s
        )));
    }
    let stride = options.stride.max(1);
    let times: Vec<f64> = series.samples.iter().map(|s| s.t_s).collect();
    let mut events: Vec<Event> = Vec::new();
    // explicit times first (checked against the run before any costly search)
    for spec in specs {
        if let EventSpec::Time(t) = *spec {
            let (t0, t1) = (times[0], times[n - 1]);
            if !(t >= t0 - 1e-9 && t <= t1 + 1e-9) {
                return Err(LoadsError::Event(format!(
                    "time {t} s is outside the run ({t0} … {t1} s)"
                )));
            }
            let i = (0..n)
                .min_by(|&a, &b| (times[a] - t).abs().total_cmp(&(times[b] - t).abs()))
                .unwrap_or(0);
            events.push(Event {
                index: i,
                time_s: times[i],
                label: format!("time:{t}"),
                value: None,
            });
        }
    }
    let first = times.partition_point(|&t| t < options.after_s);
    if first >= n && specs.iter().any(|s| !matches!(s, EventSpec::Time(_))) {
        return Err(LoadsError::Event(format!(
            "no sample at or after {} s",
            options.after_s
        )));
    }
    let mut out: Vec<Event> = Vec::new();
    let mut time_events = events.into_iter();
    // the values already evaluated, per quantity and sample: `max:` and `min:` of one
    // quantity share its history (a sectional value builds a whole case per sample)
    let mut known: HashMap<String, HashMap<usize, f64>> = HashMap::new();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut planned = 0usize;
    let mut history = |quantity: &Quantity, indices: &[usize]| -> Result<Vec<f64>, LoadsError> {
        let memo = known.entry(quantity.label()).or_default();
        let missing: Vec<usize> = indices
            .iter()
            .copied()
            .filter(|i| !memo.contains_key(i))
            .collect();
        if !missing.is_empty() {
            if quantity.is_sectional() {
                planned += missing.len();
            }
            let total = planned;
            let tick = || {
                let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(d, total);
            };
            let values = quantity_history_ticking(series, quantity, &missing, ctx, &tick)?;
            memo.extend(missing.into_iter().zip(values));
        }
        Ok(indices
            .iter()
            .map(|i| memo.get(i).copied().unwrap_or(f64::NAN))
            .collect())
    };
    for spec in specs {
        let (quantity, count, sign, kind) = match *spec {
            EventSpec::Time(_) => {
                if let Some(e) = time_events.next() {
                    out.push(e);
                }
                continue;
            }
            EventSpec::Max { quantity, count } => (quantity, count, 1.0, "max"),
            EventSpec::Min { quantity, count } => (quantity, count, -1.0, "min"),
        };
        if quantity.needs_context() && ctx.is_none() {
            // report before any expensive evaluation
            quantity_history(series, &quantity, &[], None)?;
        }
        // only the sectional quantities are costly enough for a coarse search
        let stride = if quantity.is_sectional() { stride } else { 1 };
        // spaced from the extremes already chosen only: an explicit time is the user's
        // own instant and takes no extreme's place
        let far_from = |i: usize, chosen: &[Event]| {
            chosen
                .iter()
                .filter(|e| e.value.is_some())
                .all(|e| (e.time_s - times[i]).abs() >= options.min_spacing_s)
        };
        let coarse: Vec<usize> = (first..n).step_by(stride).collect();
        let mut values = history(&quantity, &coarse)?;
        let mut indices = coarse;
        if stride > 1 {
            // refine: every sample within a stride of the best coarse candidates that are
            // far enough from the events already chosen
            let mut order: Vec<usize> = (0..indices.len())
                .filter(|&k| far_from(indices[k], &out))
                .collect();
            order.sort_by(|&a, &b| (sign * values[b]).total_cmp(&(sign * values[a])));
            let mut extra: Vec<usize> = Vec::new();
            for &k in order.iter().take(4 * count) {
                let c = indices[k];
                let lo = c.saturating_sub(stride - 1).max(first);
                let hi = (c + stride - 1).min(n - 1);
                extra.extend((lo..=hi).filter(|i| (i - first) % stride != 0));
            }
            extra.sort_unstable();
            extra.dedup();
            let v = history(&quantity, &extra)?;
            indices.extend(extra);
            values.extend(v);
        }
        let mut order: Vec<usize> = (0..indices.len()).collect();
        order.sort_by(|&a, &b| (sign * values[b]).total_cmp(&(sign * values[a])));
        let mut taken = 0;
        for k in order {
            if taken == count {
                break;
            }
            let i = indices[k];
            if !far_from(i, &out) || !values[k].is_finite() {
                continue;
            }
            out.push(Event {
                index: i,
                time_s: times[i],
                label: format!("{kind}:{}", quantity.label()),
                value: Some(values[k]),
            });
            taken += 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::timedomain::Sample;

    fn series(values: &[f64]) -> TimeSeries {
        TimeSeries {
            samples: values
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let mut s = Sample {
                        t_s: i as f64 * 0.5,
                        ..Sample::default()
                    };
                    s.motion[2] = v;
                    s.forces.froude_krylov[2] = 2.0 * v;
                    s.forces.radiation[2] = -v;
                    s
                })
                .collect(),
            ..TimeSeries::default()
        }
    }

    #[test]
    fn parse_round_trip_and_errors() {
        for (t, q) in [
            (
                "max:vbm@0.5",
                Quantity::VerticalBendingMoment { x_fraction: 0.5 },
            ),
            (
                "min:shear@0.25",
                Quantity::VerticalShearForce { x_fraction: 0.25 },
            ),
            ("max:heave", Quantity::HeaveForce),
            (
                "max:relmotion@60,0,5",
                Quantity::RelativeMotion {
                    point_model: [60.0, 0.0, 5.0],
                },
            ),
        ] {
            let s = EventSpec::parse(t).unwrap();
            let quantity = match s {
                EventSpec::Max { quantity, .. } | EventSpec::Min { quantity, .. } => quantity,
                EventSpec::Time(_) => panic!(),
            };
            assert_eq!(quantity, q);
            assert_eq!(t.split_once(':').unwrap().1, q.label());
        }
        assert_eq!(
            EventSpec::parse("max:pitch*3").unwrap(),
            EventSpec::Max {
                quantity: Quantity::PitchMoment,
                count: 3
            }
        );
        assert_eq!(
            EventSpec::parse("time:12.5").unwrap(),
            EventSpec::Time(12.5)
        );
        for bad in [
            "vbm",
            "max:vbm",
            "max:foo",
            "avg:heave",
            "max:heave*0",
            "time:x",
            "max:motion@7",
        ] {
            assert!(EventSpec::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn extremes_respect_the_spacing_and_the_start() {
        // peaks at samples 4 (3.0), 6 (2.9), 20 (2.5); troughs at 10 (−2), 30 (−1)
        let mut v = vec![0.0; 40];
        v[4] = 3.0;
        v[6] = 2.9;
        v[20] = 2.5;
        v[10] = -2.0;
        v[30] = -1.0;
        v[1] = 10.0; // before after_s
        let ts = series(&v);
        let opts = EventOptions {
            min_spacing_s: 2.0,
            after_s: 1.0,
            stride: 1,
        };
        let specs = [
            EventSpec::Max {
                quantity: Quantity::Motion { dof: 2 },
                count: 2,
            },
            EventSpec::Min {
                quantity: Quantity::Motion { dof: 2 },
                count: 1,
            },
            EventSpec::Time(15.0),
        ];
        let e = select_events(&ts, &specs, &opts, None).unwrap();
        let idx: Vec<usize> = e.iter().map(|e| e.index).collect();
        // 6 is only 1 s from 4: skipped for 20
        assert_eq!(idx, vec![4, 20, 10, 30]);
        assert_eq!(e[0].value, Some(3.0));
        assert_eq!(e[3].label, "time:15");
        // an explicit time does not keep extremes away (issue 24 item 18: it had blocked
        // them silently): time 10 s is sample 20, the third peak, which is still taken
        let e = select_events(
            &ts,
            &[
                EventSpec::Max {
                    quantity: Quantity::Motion { dof: 2 },
                    count: 3,
                },
                EventSpec::Time(10.0),
            ],
            &opts,
            None,
        )
        .unwrap();
        let idx: Vec<usize> = e.iter().map(|e| e.index).collect();
        assert_eq!((idx[0], idx[1], idx[3]), (4, 20, 20));
        // the third maximum (a zero sample) keeps 2 s (4 samples) from the first two
        assert!(
            idx[2].abs_diff(4) >= 4 && idx[2].abs_diff(20) >= 4,
            "{idx:?}"
        );
        assert_eq!(e[1].value, Some(2.5));
        assert_eq!(e[3].label, "time:10");
        // heave force = FK + radiation = v
        let e = select_events(
            &ts,
            &[EventSpec::Min {
                quantity: Quantity::HeaveForce,
                count: 1,
            }],
            &opts,
            None,
        )
        .unwrap();
        assert_eq!(e[0].index, 10);
        assert_eq!(e[0].value, Some(-2.0));
        // sectional quantities need a context
        assert!(matches!(
            select_events(
                &ts,
                &[EventSpec::Max {
                    quantity: Quantity::VerticalBendingMoment { x_fraction: 0.5 },
                    count: 1
                }],
                &opts,
                None
            ),
            Err(LoadsError::Event(_))
        ));
        assert!(select_events(&ts, &[EventSpec::Time(100.0)], &opts, None).is_err());
    }
}
