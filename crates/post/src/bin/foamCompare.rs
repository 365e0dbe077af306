//! `foamCompare`: compare two OpenFOAM runs of the same case, and measure a dam break's
//! water front and column height against Martin & Moyce (1952).
//!
//! ```text
//! foamCompare fields --case A --ref B [--field alpha.water] [--csv out.csv]
//!     [--check-mean TOL[:TMAX]]... [--check-volume TOL[:TMAX]] [--check-bounds TOL[:TMAX]]
//! foamCompare front --case A [--ref B] [--png out.png] [--csv out.csv]
//!     [--mm-front CSV --mm-height CSV] [--horizontal x] [--vertical y]
//! foamCompare settling --track particleTrack.dat --case CFD --tol REL [--surface Z]
//!     [--check-rest] [--diameter D --density RHO] [--png out.png] [--csv out.csv]
//! foamCompare pouring --series surfaceElevation.dat --area A [--case CFD] [--probe NAME]
//!     [--initial-level Z0] [--particle-diameter D] [--pour-end T] [--final-window S]
//!     [--delay S] [--tol-during M] [--tol-final M] [--final-reference Z] [--tol-volume REL]
//!     [--tol-alpha-bound A] [--solid-volume-column] [--png out.png] [--csv out.csv]
//! foamCompare ergun --case CFD --grains bed.data --taps ZA:ZB [--check-ergun RE:TOL]...
//!     [--check-law RE:TOL]... [--png out.png] [--csv out.csv]
//! foamCompare fluidisation --case CFD --grains bed.data --taps ZA:ZB --span ZLO:ZHI
//!     --tol-umf REL [--start T] [--png out.png] [--csv out.csv]
//! ```
//!
//! Checks print one line each, `CHECK <name> measured=<x> reference=<y> tol=<t> PASS|FAIL`.
//! Exit status: 0 when all is well, 1 on an error (message `error: ...` on stderr),
//! 2 on a command-line usage error, 3 when a check failed.
#![allow(non_snake_case)]

use cfdem_post::check::{Check, TolSpec};
use cfdem_post::front::Axis;
use cfdem_post::report::Pair;
use cfdem_post::{disturbance, ergun, fields, front, pouring, settling, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Compare OpenFOAM runs of the same case and check them against tolerances.
#[derive(Parser, Debug)]
#[command(name = "foamCompare", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Compare a scalar field of two runs on the same mesh at every common write time:
    /// volume-weighted mean |a-b|, liquid volume sum(a V), min and max.
    Fields(FieldsArgs),
    /// Water front (leading edge of the liquid: the furthest alpha = 0.5 crossing from the
    /// wall along any horizontal row of cells) and column height at the wall, for every
    /// write time; plot against time, with Martin & Moyce (1952) data when given.
    Front(FrontArgs),
    /// Terminal velocity of a single settling particle (model.md Table I) from the particle
    /// track of a coupled run, against the drag law of the run (at the particle's mean void
    /// fraction, fluid at rest) and Schiller-Naumann; plot of the speed history with the
    /// reference histories; optional checks that the particle ends at rest on the floor.
    Settling(SettlingArgs),
    /// Water level rise by particle pouring (model.md Table II) from the series of the
    /// surface elevation probe: the level during pouring against the inserted grain volume
    /// z0 + N(t) Vp / A, the final level (mean over the last seconds), the liquid volume
    /// sum(eps_f alpha V), the waves after pouring; plot of the elevation with the
    /// theoretical lines, its deviation and the volume change.
    Pouring(PouringArgs),
    /// Pressure drop of a fixed bed of grains (tutorials/ergun) between two taps inside it,
    /// at every write time, against Ergun's equation, the run's drag law and Di Felice's,
    /// each at the mean eps_f between the taps and the superficial velocity; plot of Δp
    /// against U_s.
    Ergun(ErgunArgs),
    /// Fluidisation of a bed of grains while the inflow is raised: the pressure drop across
    /// the bed against U_s, the bed's buoyant weight per area, U_mf where the fixed-bed
    /// branch reaches it, against the Wen & Yu correlation; plot of Δp against U_s.
    Fluidisation(FluidisationArgs),
    /// Self-induced disturbance of a particle held in a uniform stream through a periodic
    /// box (tutorials/heldParticle): the measured disturbance of its kernel velocity (box
    /// mean minus cell velocity, along the drag) against the fluidVelocityModel's estimate
    /// (track columns Usx Usy Usz) at every write time.
    Disturbance(DisturbanceArgs),
}

#[derive(Args, Debug)]
struct DisturbanceArgs {
    /// The case (fields U, voidfraction, V; the track postProcessing/particles/0/particleTrack.dat).
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// Check the write times from this one on.
    #[arg(long, default_value_t = 0.0)]
    from: f64,
    /// Largest accepted |model / measured - 1| over the checked write times.
    #[arg(long)]
    tol: f64,
    /// Name of the check (CHECK disturbance[NAME]).
    #[arg(long, default_value = "model")]
    name: String,
}

#[derive(Args, Debug)]
struct ErgunArgs {
    /// The CFD case: constant/ (drag law, liquid, g), cell volumes and centres, write times
    /// with p_rgh, voidfraction and U.
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// The LIGGGHTS data file of the grains (write_data, atom style granular).
    #[arg(long, value_name = "FILE")]
    grains: PathBuf,
    /// Heights [m] of the two pressure taps inside the bed (the nearest cell layers).
    #[arg(long, value_name = "ZA:ZB")]
    taps: Pair,
    /// Check the pressure drop against Ergun's at the write time whose Re is nearest RE
    /// (within 20 % of it), relative tolerance TOL. Repeatable.
    #[arg(long, value_name = "RE:TOL")]
    check_ergun: Vec<Pair>,
    /// The same against the fixed-bed value of the run's own drag law. Repeatable.
    #[arg(long, value_name = "RE:TOL")]
    check_law: Vec<Pair>,
    #[command(flatten)]
    out: BedOutputs,
}

/// The outputs of the packed-bed commands (`ergun`, `fluidisation`).
#[derive(Args, Debug)]
struct BedOutputs {
    /// Write the plot of Δp against U_s to this PNG file.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Write the samples to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// TrueType font for the plot text.
    #[arg(long, value_name = "FILE")]
    font: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct FluidisationArgs {
    /// The CFD case (as for `ergun`).
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// The LIGGGHTS data file of the grains (write_data, atom style granular).
    #[arg(long, value_name = "FILE")]
    grains: PathBuf,
    /// Heights [m] of two taps inside the fixed bed: its mean eps_f at the first write time
    /// with inflow.
    #[arg(long, value_name = "ZA:ZB")]
    taps: Pair,
    /// Heights [m] of the taps under and over the (expanded) bed: the pressure drop across it.
    #[arg(long, value_name = "ZLO:ZHI")]
    span: Pair,
    /// Relative tolerance of U_mf against Wen & Yu.
    #[arg(long, value_name = "REL")]
    tol_umf: f64,
    /// Only write times t >= T count (e.g. the end of a settling period without inflow).
    #[arg(long, value_name = "T", default_value_t = 0.0)]
    start: f64,
    #[command(flatten)]
    out: BedOutputs,
}

#[derive(Args, Debug)]
struct FieldsArgs {
    /// The case checked (its 0/V and 0/C give the mesh).
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// The reference case, run on the same mesh.
    #[arg(long = "ref", value_name = "DIR")]
    reference: PathBuf,
    /// The scalar field compared.
    #[arg(long, default_value = "alpha.water")]
    field: String,
    /// Write the per-time table to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Check the worst volume-weighted mean |a-b| over write times t <= TMAX (all times if
    /// no TMAX) against TOL. Repeatable.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_mean: Vec<TolSpec>,
    /// Check the worst relative difference of sum(a V) between the runs.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_volume: Vec<TolSpec>,
    /// Check how far the case's values leave [0, 1]: max(-min, max-1, 0).
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_bounds: Vec<TolSpec>,
    /// Check how far the case's values leave the reference's [min, max] at the same time:
    /// max(min_ref - min_case, max_case - max_ref, 0).
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_bounds_vs_ref: Vec<TolSpec>,
    /// Check the relative change of the case's sum(a V) from its first write time.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_conservation: Vec<TolSpec>,
}

#[derive(Args, Debug)]
struct FrontArgs {
    /// The case measured (its 0/C gives the cell centres; its first write time the column).
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// A second run of the same case, drawn alongside.
    #[arg(long = "ref", value_name = "DIR")]
    reference: Option<PathBuf>,
    /// The phase-fraction field (liquid where >= 0.5).
    #[arg(long, default_value = "alpha.water")]
    field: String,
    /// Write the plot (front on top, height below) to this PNG file.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Write the series to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Martin & Moyce front data, columns T,Z (T = n t sqrt(g/a), Z = x/a).
    #[arg(long, value_name = "CSV")]
    mm_front: Option<PathBuf>,
    /// Martin & Moyce height data, columns tau,H (tau = t sqrt(g/a), H = eta/(n^2 a)).
    #[arg(long, value_name = "CSV")]
    mm_height: Option<PathBuf>,
    /// Axis the front runs along (rows of cells are lines along it).
    #[arg(long, default_value = "x", value_parser = axis())]
    horizontal: Axis,
    /// Vertical axis [default: the direction of constant/g, else y].
    #[arg(long, value_parser = axis())]
    vertical: Option<Axis>,
    /// Column width a [m] [default: the front at the first write time, i.e. the column's
    /// widest row].
    #[arg(long, value_name = "M")]
    column_width: Option<f64>,
    /// Column height h0 [m] [default: the height at the first write time].
    #[arg(long, value_name = "M")]
    column_height: Option<f64>,
    /// Gravity [m/s^2] [default: |g| of constant/g, else 9.81].
    #[arg(long, value_name = "M/S2")]
    g: Option<f64>,
    /// Plot dimensionless (Z vs T, H vs tau) even without Martin & Moyce data.
    #[arg(long)]
    dimensionless: bool,
    /// Legend label of the case [default: its folder name].
    #[arg(long)]
    label: Option<String>,
    /// Legend label of the reference [default: its folder name].
    #[arg(long)]
    ref_label: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    #[arg(long, value_name = "FILE")]
    font: Option<PathBuf>,
    /// Check the worst |Z_case - Z_ref| (front difference in units of a) at common times.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_front: Vec<TolSpec>,
    /// Check the worst |H_case - H_ref| (height difference in units of h0) at common times.
    #[arg(long, value_name = "TOL[:TMAX]")]
    check_height: Vec<TolSpec>,
}

#[derive(Args, Debug)]
struct SettlingArgs {
    /// The particle track written by cfdemSolverVOF
    /// (postProcessing/particles/<startTime>/particleTrack.dat).
    #[arg(long, value_name = "FILE")]
    track: PathBuf,
    /// The CFD case: constant/couplingProperties (drag law, LIGGGHTS script),
    /// constant/transportProperties (rho, nu of the phases) and constant/g.
    #[arg(long = "case", value_name = "DIR")]
    case: PathBuf,
    /// Relative tolerance of the terminal velocity check (e.g. 0.01 one-way, 0.05 two-way).
    #[arg(long, value_name = "REL")]
    tol: f64,
    /// Particle diameter [m] [default: `set ... diameter D` of the LIGGGHTS script].
    #[arg(long, value_name = "M")]
    diameter: Option<f64>,
    /// Particle density [kg/m3] [default: `set ... density RHO` of the LIGGGHTS script].
    #[arg(long, value_name = "KG/M3")]
    density: Option<f64>,
    /// The LIGGGHTS script [default: liggghtsScript of couplingProperties].
    #[arg(long, value_name = "FILE")]
    dem_script: Option<PathBuf>,
    /// The particle of the track [default: the only one].
    #[arg(long)]
    id: Option<i64>,
    /// Height of the initial free surface [m]: the particle is released in the gas (second
    /// phase) above the liquid (first phase); the terminal velocity is measured in the
    /// liquid and its reference history starts at the measured entry.
    #[arg(long, value_name = "Z")]
    surface: Option<f64>,
    /// Height of the floor [m].
    #[arg(long, value_name = "Z", default_value_t = 0.0)]
    floor: f64,
    /// The window ends before the centre comes this close to the floor [m] [default: 1.5 d].
    #[arg(long, value_name = "M")]
    floor_clearance: Option<f64>,
    /// The window starts at the first sample within this fraction of the plateau speed (the
    /// median speed of the later half of the candidate samples).
    #[arg(long, value_name = "REL", default_value_t = 0.01)]
    window_tol: f64,
    /// Fewest samples in the window.
    #[arg(long, value_name = "N", default_value_t = 10)]
    min_window: usize,
    /// Release time [s] (the particle is at rest then).
    #[arg(long, value_name = "T", default_value_t = 0.0)]
    release_time: f64,
    /// Release height of the centre [m] [default: create_atoms of the LIGGGHTS script, else
    /// the first sample].
    #[arg(long, value_name = "Z")]
    release_height: Option<f64>,
    /// Also check that the particle ends at rest on the floor: |v| at the last sample and
    /// the centre at d/2 above the floor.
    #[arg(long)]
    check_rest: bool,
    /// Largest |v| [m/s] at the last sample for the rest check.
    #[arg(long, value_name = "M/S", default_value_t = 1e-3)]
    rest_speed: f64,
    /// Relative tolerance of the rest height d/2.
    #[arg(long, value_name = "REL", default_value_t = 0.1)]
    rest_height_tol: f64,
    /// Gravity [m/s^2] [default: |g| of constant/g, else 9.81]; it must point along -z.
    #[arg(long, value_name = "M/S2")]
    g: Option<f64>,
    /// Write the plot (speed, zoom on the window, height) to this PNG file.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Write the measured and reference speeds to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Legend label of the run [default: the case folder name].
    #[arg(long)]
    label: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    #[arg(long, value_name = "FILE")]
    font: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct PouringArgs {
    /// The series of the surface elevation probe
    /// (postProcessing/surfaceElevation/<startTime>/surfaceElevation.dat).
    #[arg(long, value_name = "FILE")]
    series: PathBuf,
    /// The CFD case: its LIGGGHTS script (liggghtsScript of constant/couplingProperties)
    /// gives the defaults of --particle-diameter, --rate and --n-total.
    #[arg(long = "case", value_name = "DIR")]
    case: Option<PathBuf>,
    /// The probe (a column of the series) [default: the only one].
    #[arg(long)]
    probe: Option<String>,
    /// Initial free-surface level z0 [m] [default: the elevation of the first sample].
    #[arg(long, value_name = "Z")]
    initial_level: Option<f64>,
    /// Horizontal cross-section of the tank [m2].
    #[arg(long, value_name = "M2")]
    area: f64,
    /// Grain diameter [m] [default: radius of the particletemplate/sphere of the script].
    #[arg(long, value_name = "M")]
    particle_diameter: Option<f64>,
    /// End of pouring [s] [default: the first sample with the largest particle count].
    #[arg(long, value_name = "T")]
    pour_end: Option<f64>,
    /// Length of the final window the final level is averaged over [s].
    #[arg(long, value_name = "S", default_value_t = 0.5)]
    final_window: f64,
    /// Time a grain takes from its insertion to the liquid [s]: the theory is N(t - delay)
    /// and the pouring window ends delay after the end of pouring (0: inserted under water).
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    delay: f64,
    /// Nominal insertion rate [grains/s] of the second reference line [default:
    /// particlerate of the script's insert/rate/region].
    #[arg(long, value_name = "N/S")]
    rate: Option<f64>,
    /// Grains inserted in all by the nominal line [default: nparticles of the script].
    #[arg(long, value_name = "N")]
    n_total: Option<f64>,
    /// Check the worst |level - theory| over the pouring window against this [m].
    #[arg(long, value_name = "M")]
    tol_during: Option<f64>,
    /// Check the final level (mean over the final window) against --final-reference within
    /// this [m].
    #[arg(long, value_name = "M")]
    tol_final: Option<f64>,
    /// Reference of the final level [m] [default: z0 + N_end Vp / A, N_end the particle
    /// count of the last sample].
    #[arg(long, value_name = "Z")]
    final_reference: Option<f64>,
    /// Check the worst relative change |V - V0| / V0 of the liquid volume against this.
    #[arg(long, value_name = "REL", default_value_t = 1e-6)]
    tol_volume: f64,
    /// Check how far alpha1 leaves [0, 1] over the run (the alphaMin/alphaMax columns of
    /// the series; FAIL without them) against this.
    #[arg(long, value_name = "A")]
    tol_alpha_bound: Option<f64>,
    /// Theory from the solidVolume column of the series, z0 + V_s(t - delay) / A, instead
    /// of N(t - delay) Vp / A (grains of several sizes; the nominal line then uses the mean
    /// grain volume of the last sample).
    #[arg(long)]
    solid_volume_column: bool,
    /// Half width of the band around the final mean for the time the level settles [m]
    /// [default: --tol-final / 4, else 2.5e-4].
    #[arg(long, value_name = "M")]
    settle_band: Option<f64>,
    /// Write the plot (elevation, deviation from the theory, liquid volume) to this PNG.
    #[arg(long, value_name = "FILE")]
    png: Option<PathBuf>,
    /// Write the series with the theory to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Legend label of the run [default: the folder name of --case, else "measured"].
    #[arg(long)]
    label: Option<String>,
    /// Title of the plot [default: from the settings].
    #[arg(long)]
    title: Option<String>,
    /// TrueType font for the plot text [default: DejaVuSans from fonts-dejavu-core].
    #[arg(long, value_name = "FILE")]
    font: Option<PathBuf>,
}

/// The report of a subcommand on stdout.
fn run<O>(
    f: fn(&O, &mut dyn std::io::Write) -> Result<Vec<Check>>,
    o: impl Into<O>,
) -> Result<Vec<Check>> {
    f(&o.into(), &mut std::io::stdout())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Fields(a) => run(fields::run, a),
        Command::Front(a) => run(front::run, a),
        Command::Settling(a) => run(settling::run, a),
        Command::Pouring(a) => run(pouring::run, a),
        Command::Ergun(a) => run(ergun::run_ergun, a),
        Command::Fluidisation(a) => run(ergun::run_fluidisation, a),
        Command::Disturbance(a) => run(disturbance::run, a),
    };
    match result {
        Ok(checks) => report(&checks),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

/// Prints the check lines (notes on stderr); exit status 3 if any failed.
fn report(checks: &[Check]) -> ExitCode {
    use std::io::Write as _;
    for c in checks {
        if let Some(n) = &c.note {
            eprintln!("note: {n}");
        }
        let _ = writeln!(std::io::stdout(), "{c}");
    }
    if checks.iter().all(Check::passed) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    }
}

/// `--horizontal`, `--vertical`: x, y or z (listed by `--help`).
fn axis() -> impl clap::builder::TypedValueParser<Value = Axis> {
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(["x", "y", "z"]).map(|s| s.parse().unwrap_or(Axis::X))
}

// The command line to the settings of the library (clap stays here).

impl From<DisturbanceArgs> for disturbance::Options {
    fn from(a: DisturbanceArgs) -> Self {
        Self {
            case: a.case,
            from: a.from,
            tol: a.tol,
            name: a.name,
        }
    }
}

impl From<ErgunArgs> for ergun::ErgunOptions {
    fn from(a: ErgunArgs) -> Self {
        Self {
            case: a.case,
            grains: a.grains,
            taps: a.taps,
            check_ergun: a.check_ergun,
            check_law: a.check_law,
            out: a.out.into(),
        }
    }
}

impl From<BedOutputs> for ergun::BedOutputs {
    fn from(a: BedOutputs) -> Self {
        Self {
            png: a.png,
            csv: a.csv,
            font: a.font,
        }
    }
}

impl From<FluidisationArgs> for ergun::FluidisationOptions {
    fn from(a: FluidisationArgs) -> Self {
        Self {
            case: a.case,
            grains: a.grains,
            taps: a.taps,
            span: a.span,
            tol_umf: a.tol_umf,
            start: a.start,
            out: a.out.into(),
        }
    }
}

impl From<FieldsArgs> for fields::Options {
    fn from(a: FieldsArgs) -> Self {
        Self {
            case: a.case,
            reference: a.reference,
            field: a.field,
            csv: a.csv,
            check_mean: a.check_mean,
            check_volume: a.check_volume,
            check_bounds: a.check_bounds,
            check_bounds_vs_ref: a.check_bounds_vs_ref,
            check_conservation: a.check_conservation,
        }
    }
}

impl From<FrontArgs> for front::Options {
    fn from(a: FrontArgs) -> Self {
        Self {
            case: a.case,
            reference: a.reference,
            field: a.field,
            png: a.png,
            csv: a.csv,
            mm_front: a.mm_front,
            mm_height: a.mm_height,
            horizontal: a.horizontal,
            vertical: a.vertical,
            column_width: a.column_width,
            column_height: a.column_height,
            g: a.g,
            dimensionless: a.dimensionless,
            label: a.label,
            ref_label: a.ref_label,
            font: a.font,
            check_front: a.check_front,
            check_height: a.check_height,
        }
    }
}

impl From<SettlingArgs> for settling::Options {
    fn from(a: SettlingArgs) -> Self {
        Self {
            track: a.track,
            case: a.case,
            tol: a.tol,
            diameter: a.diameter,
            density: a.density,
            dem_script: a.dem_script,
            id: a.id,
            surface: a.surface,
            floor: a.floor,
            floor_clearance: a.floor_clearance,
            window_tol: a.window_tol,
            min_window: a.min_window,
            release_time: a.release_time,
            release_height: a.release_height,
            check_rest: a.check_rest,
            rest_speed: a.rest_speed,
            rest_height_tol: a.rest_height_tol,
            g: a.g,
            png: a.png,
            csv: a.csv,
            label: a.label,
            font: a.font,
        }
    }
}

impl From<PouringArgs> for pouring::Options {
    fn from(a: PouringArgs) -> Self {
        Self {
            series: a.series,
            case: a.case,
            probe: a.probe,
            initial_level: a.initial_level,
            area: a.area,
            particle_diameter: a.particle_diameter,
            pour_end: a.pour_end,
            final_window: a.final_window,
            delay: a.delay,
            rate: a.rate,
            n_total: a.n_total,
            tol_during: a.tol_during,
            tol_final: a.tol_final,
            final_reference: a.final_reference,
            tol_volume: a.tol_volume,
            tol_alpha_bound: a.tol_alpha_bound,
            solid_volume_column: a.solid_volume_column,
            settle_band: a.settle_band,
            png: a.png,
            csv: a.csv,
            label: a.label,
            title: a.title,
            font: a.font,
        }
    }
}
