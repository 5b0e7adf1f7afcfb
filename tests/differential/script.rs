//! One random script of calls, played on an FMI 2.0 and an FMI 3.0 Co-Simulation instance of
//! the valve side by side: every status, and every output read after a call, must be the same
//! where the two standards make them equal (shared by `tests/differential.rs` and the cargo
//! fuzz target `differential`).

/// One instance seen through the calls both versions have. FMI 2.0's fmi2SetupExperiment and
/// fmi2EnterInitializationMode are FMI 3.0's one fmi3EnterInitializationMode; statuses are the
/// numbers both standards give (OK 0, Error 3, Fatal 4).
pub trait Version {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> u32;
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> u32;
    fn set_model(&mut self, model: i32) -> u32;
    fn exit_initialization(&mut self) -> u32;
    fn step(&mut self, t: f64, h: f64) -> u32;
    fn get_real(&mut self, vr: u32) -> (u32, u64);
    fn get_stuck(&mut self) -> (u32, bool);
    fn terminate(&mut self) -> u32;
    fn reset(&mut self) -> u32;
    /// Saves an FMU state (replacing the one saved before).
    fn save(&mut self) -> u32;
    /// Restores the saved FMU state (Error when there is none).
    fn restore(&mut self) -> u32;
}

/// A value for an argument: mostly ordinary, sometimes at an edge.
fn value(next: &mut impl FnMut() -> u64) -> f64 {
    const EDGES: [f64; 9] = [
        0.0,
        -1.0,
        100.0,
        1e300,
        -0.5,
        f64::NAN,
        f64::INFINITY,
        50.0,
        0.01,
    ];
    if next().is_multiple_of(4) {
        EDGES[(next() % 9) as usize]
    } else {
        (next() % 12_000) as f64 / 100.0 - 10.0
    }
}

/// Plays `calls` calls drawn from `next` on both instances; `Err` names the first difference.
/// Reading the outputs is a call of the script like any other (a get refused in the wrong
/// state moves an instance to Error, in both versions alike). Returns how many steps both took.
pub fn play(
    next: &mut impl FnMut() -> u64,
    calls: usize,
    fmi2: &mut impl Version,
    fmi3: &mut impl Version,
) -> Result<usize, String> {
    // The time a master would pass: where the last step both took ended (kept with a saved
    // state, so that a restore goes on from its time).
    let (mut time, mut saved_time, mut start) = (0.0, 0.0, 0.0);
    let mut steps = 0;
    for k in 0..calls {
        let (what, two, three) = match next() % 14 {
            0 => {
                start = if next().is_multiple_of(4) {
                    value(next)
                } else {
                    0.0
                };
                let stop = (next().is_multiple_of(3)).then(|| value(next));
                time = start;
                let call = format!("enter initialization at {start}, stop {stop:?}");
                (
                    call,
                    fmi2.enter_initialization(start, stop),
                    fmi3.enter_initialization(start, stop),
                )
            }
            1 | 2 => {
                // vr 0 (time) is FMI 3.0's alone; 99 is no variable in either.
                let vr = [1, 1, 1, 2, 3, 4, 5, 7, 99][(next() % 9) as usize];
                let v = value(next);
                (
                    format!("set real {vr} = {v}"),
                    fmi2.set_reals(&[vr], &[v]),
                    fmi3.set_reals(&[vr], &[v]),
                )
            }
            3 => {
                let model = (next() % 7) as i32;
                (
                    format!("set model {model}"),
                    fmi2.set_model(model),
                    fmi3.set_model(model),
                )
            }
            4 => (
                "exit initialization".into(),
                fmi2.exit_initialization(),
                fmi3.exit_initialization(),
            ),
            5..=7 => {
                let t = if next().is_multiple_of(8) {
                    value(next)
                } else {
                    time
                };
                let h = if next().is_multiple_of(8) {
                    value(next)
                } else {
                    [0.01, 0.001, 0.1, 0.025][(next() % 4) as usize]
                };
                let (a, b) = (fmi2.step(t, h), fmi3.step(t, h));
                if a == 0 && b == 0 {
                    time = t + h;
                    steps += 1;
                }
                (format!("step ({t}, {h})"), a, b)
            }
            8 => ("terminate".into(), fmi2.terminate(), fmi3.terminate()),
            9 => {
                time = start;
                ("reset".into(), fmi2.reset(), fmi3.reset())
            }
            10 => {
                for vr in [1, 2, 4, 5, 7] {
                    let (a, b) = (fmi2.get_real(vr), fmi3.get_real(vr));
                    if a != b {
                        return Err(format!("call {k}: real {vr}: FMI 2.0 {a:?}, FMI 3.0 {b:?}"));
                    }
                }
                let (a, b) = (fmi2.get_stuck(), fmi3.get_stuck());
                (
                    "get stuck".into(),
                    a.0 + 100 * u32::from(a.1),
                    b.0 + 100 * u32::from(b.1),
                )
            }
            12 | 13 => {
                // What a master does: reset, initialise a valid valve, and go on stepping.
                let (fs, model, ts) = (
                    (next() % 500) as f64 / 10.0,
                    1 + (next() % 5) as i32,
                    [0.0, 0.01, 0.003][(next() % 3) as usize],
                );
                let fd = fs * (next() % 11) as f64 / 10.0;
                let op = value(next);
                start = 0.0;
                time = 0.0;
                let mut statuses = [0u32; 2];
                for (version, status) in [fmi2 as &mut dyn Version, fmi3]
                    .into_iter()
                    .zip(&mut statuses)
                {
                    *status = [
                        version.reset(),
                        version.enter_initialization(0.0, None),
                        version.set_reals(&[4, 5, 7, 1], &[fs, fd, ts, op]),
                        version.set_model(model),
                        version.exit_initialization(),
                    ]
                    .iter()
                    .fold(0, |acc, &s| acc * 8 + s);
                }
                (
                    format!("initialise fs {fs} fd {fd} Ts {ts} model {model} OP {op}"),
                    statuses[0],
                    statuses[1],
                )
            }
            _ => {
                if next().is_multiple_of(2) {
                    saved_time = time;
                    ("save a state".into(), fmi2.save(), fmi3.save())
                } else {
                    let (a, b) = (fmi2.restore(), fmi3.restore());
                    if a == 0 {
                        time = saved_time;
                    }
                    ("restore the state".into(), a, b)
                }
            }
        };
        if two != three {
            return Err(format!("call {k}, {what}: FMI 2.0 {two}, FMI 3.0 {three}"));
        }
    }
    Ok(steps)
}
