//! The stable error codes and their long explanations (`lgnc explain CODE`).

/// One error code.
#[derive(Debug, Clone, Copy)]
pub struct Code {
    pub code: &'static str,
    pub title: &'static str,
    pub explanation: &'static str,
}

macro_rules! codes {
    ($($code:literal, $title:literal, $expl:literal;)*) => {
        /// Every code lgnc emits, in numeric order.
        pub const CODES: &[Code] = &[$(Code { code: $code, title: $title, explanation: $expl }),*];
    };
}

codes! {
    "E0001", "syntax error",
        "The file does not follow the .lgn grammar at the marked place. The label says what \
         the parser expected there. lgnc skips to the next top-level item and keeps checking, \
         so later errors are reported too.\n\n    network N = spring(1 N/m) || ;   // expected a network term";
    "E0002", "nesting too deep",
        "Parentheses, brackets and braces may nest at most 64 levels deep. Deeper input is \
         refused before parsing so that no input can exhaust the stack. Split the expression \
         into named networks or constants.";
    "E0003", "invalid number",
        "A number literal is not a finite f64 (for example 1e999), or an integer was expected \
         (node counts, exponents of units). Write the value in range, or use a unit prefix.";
    "E0004", "mixed series and parallel without parentheses",
        "`a || b -- c` could mean `(a || b) -- c` or `a || (b -- c)`. lgnc gives `||` \
         (parallel) and `--` (series) the same precedence and refuses to guess: add parentheses.\n\n    \
         spring(ka) || (damper(c2) -- inerter(b1))";
    "E0005", "invalid doc comment",
        "A `///` doc comment documents the item, field or parameter that follows it. One that \
         is followed by nothing it can document is an error; use `//` for a plain comment.";
    "E0010", "unknown unit",
        "The unit is not one lgnc knows. Units are SI base and derived units (m, kg, s, N, Pa, \
         J, W, Hz, rad), with SI prefixes (mm, kN, GPa, ...), and deg, in, ft, lbf, lbm, g0, \
         g (gram), L, bar, psi, min, h. Combine them with `*`, `/` and integer powers written \
         without spaces: `N*s^2/m^2`.";
    "E0011", "unit power out of range",
        "A unit or quantity was raised to a power that is not a small integer (|n| <= 12). \
         Dimensions must have integer exponents.";
    "E0101", "unknown name",
        "The name is not defined in this file, not imported with `use`, and not a built-in. \
         Check the spelling (the help suggests close names) or add a `use` line.";
    "E0102", "duplicate definition",
        "Two items, parameters, fields or nodes in the same scope have the same name. Rename \
         one of them.";
    "E0103", "module not found",
        "A `use` names a module that does not exist. `use std::x` reads `stdlib/x.lgn` (or \
         `stdlib/x/mod.lgn`); `use \"path.lgn\"` reads a file relative to the importing file.";
    "E0104", "import outside the project",
        "Files a model names (`use` imports, tyre and road property files, a tyre's `from`, \
         a modal airframe's `file`) may not lie outside the project root, the allowed roots of `lgnc.toml` or the \
         stdlib, so that a model cannot silently read arbitrary files. The test is made on \
         the canonical path: a symbolic link inside the project that points out of it is \
         refused too, and the note says where it leads. The project root is the nearest \
         directory above the file that starts the compilation holding `lgnc.toml`, \
         `Cargo.toml` or `.git`, else that file's own directory. Move the file into the \
         project, add an `lgnc.toml` to a parent directory to widen the root, or name the \
         library's directory in the project's `lgnc.toml`:\n\n    [paths]\n    \
         allowed_roots = [\"../libs\"]   # relative to the project root";
    "E0105", "cyclic definition",
        "A network (or constant) refers to itself, directly or through others, so it has no \
         finite definition. Break the cycle.";
    "E0106", "wrong kind of item",
        "The name refers to an item of another kind: for example a tyre where a network is \
         expected. The note says what was expected.";
    "E0107", "name not exported",
        "The imported module has no item with this name.";
    "E0110", "wrong number of arguments",
        "A network or built-in was called with more positional arguments than it has \
         parameters, or a parameter without default was not given.";
    "E0111", "unknown argument",
        "A named argument does not match any parameter of the network or built-in called, or \
         the same parameter was given twice.";
    "E0112", "unknown quantity kind",
        "A parameter's type is neither a quantity kind (stiffness, damping, inertance, force, \
         length, ...) nor a unit expression such as `N*s^2/m^2`.";
    "E0120", "unknown field",
        "The block has no field of this name. The help lists the fields it accepts.";
    "E0121", "missing field",
        "A required field of this block is not given.";
    "E0122", "invalid value",
        "The value has the wrong shape for this place: for example a single quantity where a \
         tuple (x, y) or a list is expected, a network where a number is expected, or a \
         string where a name is expected.";
    "E0123", "invalid override",
        "A `with a.b = value` override names a component or field the aircraft does not have.";
    "E0124", "invalid network",
        "A netlist network is not a connected two-terminal network: a node is used by only one \
         element, a terminal is missing, or an element connects a node to itself.";
    "E0200", "dimension mismatch",
        "Quantities of different dimensions were added, compared, or passed where another \
         dimension is expected. The labels show both sides; the note gives their dimensions in \
         SI base units. For example spring(5 kg) passes a mass where a stiffness (N/m = kg/s^2) \
         is expected.";
    "E0201", "non-dimensionless exponent",
        "An exponent, or the argument of exp, log, sin, cos or sqrt of a dimensioned quantity, \
         must be a dimensionless number known at check time.";
    "E0202", "non-finite value",
        "A constant expression evaluates to infinity or NaN (for example division by zero).";
    "E0203", "value out of range",
        "The value is outside the range the field or element accepts: for example a negative \
         spring stiffness, a node count below 2, or a damping ratio above 1.";
    "E0300", "target is not positive-real",
        "A target admittance or impedance must be positive-real to be realisable by a passive \
         network of springs, dampers and inerters: no poles in Re s > 0, simple j-axis poles \
         with positive residues, and Re Q(jw) >= 0 for all w. The note says which condition \
         fails and where.";
    "E0301", "invalid target",
        "The target expression is not a rational function of `s` with numeric coefficients: \
         it uses a network, a non-integer power of s, or a function of s.";
    "E0400", "property file syntax error",
        "An MSC Adams property file (.tir, .rdf) line could not be read: sections are \
         `[NAME]`, entries `KEY = value`, comments start with `$`, tables are rows of numbers.";
    "E0401", "missing property",
        "A section or key that lgnc needs from the property file is absent.";
    "E0402", "unknown property unit",
        "The [UNITS] block names a unit lgnc does not know (it knows inch, foot, meter, mm, km, \
         newton, pound_force, kilonewton, kg, pound_mass, gram, tonne, second, millisecond, \
         radian, degree and their common spellings).";
    "E0403", "invalid property table",
        "A table such as [AIR_CURVE] must have rows of numbers with increasing first column \
         and at least two rows.";
    "E0404", "invalid property value",
        "A property value has the wrong type (text where a number is expected) or is out of \
         range (a negative radius).";
    "E0410", "invalid measured record",
        "A calibration's `record` file is CSV in the layout `lgnc sim -o DIR` writes to \
         timeseries.csv: a header naming the columns, `time_s` among them, then one line per \
         sample; lines starting with `#` are comments. Every cell of the time column and of \
         the fitted channels must be a finite number in SI units, and a record needs at least \
         two samples.";
    "E0411", "record time not regular",
        "A record's time must strictly increase, and no step may exceed twice the median \
         step: a larger one is usually lost samples. Sort the record, remove repeated \
         samples, and fill or cut gaps (or fit the parts as separate records).";
    "E0412", "unknown channel",
        "A record's `channels` name columns that both the record has and the rig's \
         simulation writes: `<gear>.<series>` with the series of timeseries.csv \
         (`stroke_m`, `strut_force_n`, `attach_force_z_n`, `tyre_fz_n`, `tyre_fx_n`, \
         `wheel_speed_rad_s`, `angle_deg`).";
    "E0500", "cannot read file",
        "A source or property file could not be read. The note gives the operating system's \
         reason.";
    "E0600", "target is zero",
        "The target admittance is identically zero: an open circuit. There is no network of \
         springs, dampers and inerters to synthesise for it.";
    "E0601", "synthesis method does not apply",
        "The chosen --method cannot realise this target: Foster forms need Q or 1/Q to be a \
         sum of positive partial fractions (lossless, spring-damper-only or inerter-damper-only \
         functions), and Cauer forms need every continued-fraction step to be positive. \
         `--method auto`, `brune` and `bott-duffin` realise every positive-real target.";
    "E0602", "a Brune cycle needs a lever",
        "After the Brune preamble (removing poles and zeros on the jw axis, at 0 and at \
         infinity, and the minimum real part) a minimum function remains. Brune's cycle \
         realises it with an ideal transformer, which mechanically is a lever. Pass \
         --allow-levers, or use --method bott-duffin for a network of springs, dampers and \
         inerters only.";
    "E0603", "synthesis failed numerically",
        "A removal step could not be carried out in floating point (for example a residue \
         that should be positive came out negative because the target is nearly degenerate). \
         The note names the step. Try another --method.";
    "E0604", "synthesised network does not match the target",
        "lgnc re-derives the admittance of every network it synthesises, with the same \
         network algebra as `lgnc admittance`, and compares it with the target at 200 \
         frequencies on the jw axis. A relative mismatch above 1e-8 is reported instead of a \
         wrong network (exit code 3).";
    "E0700", "target has a zero denominator",
        "The denominator of a target admittance or impedance is the zero polynomial: its \
         terms cancel (`1 / (s - s)`), so the target has no value at any frequency. Check the \
         signs and coefficients of the denominator.";
    "E0701", "admittance is not finite",
        "Every element value of the network is a finite number, but its admittance overflows \
         f64 (about 1.8e308): a lever scales the admittance of the network behind it by the \
         square of its ratio, and series and parallel chains multiply coefficients. lgnc \
         checks this at check time, so that no later command prints `inf`. Scale the values \
         to those of a real strut.";
    "E0702", "singular netlist",
        "The nodal equations of a netlist have no unique solution: part of the network floats, \
         with no element path that fixes its velocity relative to the terminals (or a lever \
         loop over-constrains it). Connect every node to the terminals through an element.";
    "E0710", "unknown mass configuration",
        "A landing case's `config` names the airframe's mass configuration (its `config` \
         blocks: OEM, MLM, MTOM, ...). A study lands its aircraft in that case, so the name \
         must be one the aircraft's stick-model airframe defines. A modal-form airframe has \
         one mass and ignores `config`.";
    "E0711", "gear cannot be simulated",
        "A study simulates every gear of its aircraft, and the simulator places the axle from \
         the gear's `lengths` block (body, piston, axle). A gear without it can be analysed \
         but not landed: add the block, or leave the gear out of the aircraft.";
    "E0712", "gear cannot be simulated",
        "A gear in a study needs at least one tyre, positive masses of body, piston and \
         axle, a positive body length and a positive wheel inertia.";
    "E0713", "strut cannot be simulated",
        "The strut of a gear in a study is built as the simulator builds it, at the study's \
         start point (each design variable's `start`, else the middle of its range). A linear \
         network becomes a state space (its admittance may grow at most like an inerter's); a \
         network with nonlinear elements (orifice, gas spring) becomes a force law, which \
         exists only when those elements are in parallel with each other and with the linear \
         part. `oleo(...) -- spring(...)` has neither form. A `seal_friction(mu)` is a \
         fraction of the gas force, so its force law needs a `gas_spring` in parallel. A linear \
         network whose state space rounding has given a right-half-plane pole (W0702) cannot \
         be simulated either.";
    "E0714", "strut cannot be preloaded",
        "A study's `static_stroke` preloads the struts of its gears so that each rests at \
         that stroke on the ground. A strut with a gas spring is preloaded by its F0 already; \
         a strut with no static stiffness (no spring carries a steady load) cannot be held at \
         a static stroke by any preload. Set F0 instead, add a spring, or leave the gear out \
         with `static_stroke = ... at gear = ...`. Whether a given spring reaches the static \
         stroke depends on the design point and is reported when the point is simulated.";
    "E0715", "flexibility not available",
        "A modal-form airframe (a `modal` block) gives its rigid-body properties and modes \
         directly; its modes carry no component labels, so `flexibility = wings` or \
         `wings_and_fuselage` cannot select some of them. Use `rigid` or `full`, or a stick-model \
         airframe.";
    "E0716", "network has no simulation form",
        "A network with nonlinear elements (orifice, gas spring) has no rational admittance; \
         lgnc simulates it by its force law F = f(stroke, velocity), a sum of element forces, \
         which exists only when the nonlinear elements are in parallel with each other and \
         with the linear part. A nonlinear element in series (`orifice(...) -- \
         gas_spring(...)`) makes the network dynamic in a way neither form covers. Put the \
         elements in parallel, as `std::struts::oleo` does.";
    "E0717", "airframe cannot be built",
        "A study's stick-model airframe cannot be meshed or loaded in its landing case's mass \
         configuration: a beam section that is not positive, a configuration whose fuel and \
         payload cannot make up its mass with the gear on board, or no mass at all. `check` \
         builds every study's stick model short of its eigen-solution, so that only the \
         eigen-solution can fail at run time. The note gives the reason.";
    "E0718", "gear has no bearings",
        "A `bearing_friction(mu)` in a strut is μ times the normal loads on the strut's two \
         bearings, which the transverse force at the axle puts on them: N_upper + N_lower = \
         |T| (2ℓ + b)/b, with ℓ the lower bearing's distance above the axle and b the \
         bearings' separation at the current stroke. The gear must say where its bearings \
         are: `bearings { lower = 0.6 m; upper = 0.95 m; }`, both above the axle at full \
         extension, `lower` more than the stroke, `upper` above `lower`. Add the block, or \
         use `friction(Ff)` for a constant friction.";
    "E0730", "unknown gear role",
        "A gear's `role` is one of `main`, `nose` or `tail`, written as a bare word. The role \
         decides what a landing aggregates: the peak force (summed), the stroke efficiency \
         (averaged) and the cost of Eq. 3.36 count the `main` gears only; `nose` and `tail` \
         gears are reported per gear. Without `role`, a mirrored or off-centre-line gear is \
         `main`, so is the only gear of an aircraft or rig, and a centre-line gear among \
         others is `nose`.\n\n    gear nlg {\n        attach = (3.5 m, 0 m, 0.3 m);\n        \
         role = nose;\n        ...\n    }";
    "E0731", "aircraft has no main gear",
        "None of the aircraft's gears has the role `main`, so a landing would have no main \
         gears to sum: no peak force, no stroke efficiency, no cost. By default a mirrored or \
         off-centre-line gear is `main`, as is the only gear of an aircraft; two or more \
         gears all on the centre line (a bicycle layout, a tail-wheel pair) default to \
         `nose`. State `role = main;` in the block of the gear that carries the landing.";
    "E0750", "invalid command line",
        "The arguments do not make a command: a required argument is missing, two options \
         conflict, or a value is out of range (`-j 0`, `--points-per-decade 0`). The message \
         says which; `lgnc COMMAND --help` lists the arguments. Exit code 2.";
    "E0751", "no such item",
        "The command names a network, target, study, aircraft or airframe that the loaded \
         files do not define, or it needs one and the file has none or several. The help \
         suggests a close name and lists the items of the kind the command accepts.\n\n    \
         lgnc admittance stdlib/layouts.lgn L2opt   // did you mean `L2`?";
    "E0752", "item of the wrong kind",
        "The named item exists but is not of a kind the command accepts: `lgnc admittance` \
         takes a network or target, `lgnc sim` a study, `lgnc modes` an aircraft or airframe, \
         `lgnc export` a network. The label points at the item's definition.";
    "E0753", "unknown --set name",
        "A `--set NAME=VALUE` names something that is neither a parameter of the item being \
         analysed (admittance, lower, bode, export, synth) nor a design variable of the study \
         being simulated (sim). The note lists the names it can set; the help suggests the \
         closest. Exit code 2.";
    "E0754", "invalid --set value",
        "The value of a `--set` is not a constant quantity (a number with an optional unit, \
         `pi`, `+ - * / ^` and parentheses), has the wrong dimension for the name it sets, \
         or is not finite. Bare numbers are SI: `--set c1=411` is 411 N*s/m.";
    "E0755", "parameter without a value",
        "A network or target has a parameter without a default, and no `--set` gives it a \
         value, so its admittance has no numbers. The help shows the `--set` to add.";
    "E0756", "network has no admittance",
        "The network contains an orifice or a gas spring. Their force laws are nonlinear, so \
         the network has no rational admittance, no Bode diagram, no state space and no linear \
         electrical analogue. `lgnc lower` gives its force law instead, and `lgnc sim` \
         simulates it.";
    "E0757", "admittance could not be formed",
        "An element value is not finite at the given parameter values (an overflow, a \
         division by zero), or a netlist's terminals are not connected and its node equations \
         are singular. The label points at the value or the netlist.";
    "E0758", "network cannot be lowered",
        "`lgnc lower` turns a network into b-infinity, d0 and a state space, or a nonlinear \
         network into a force law. An admittance whose numerator degree exceeds the \
         denominator's by more than one (more than an inerter at high frequency), one with \
         non-finite coefficients, one whose state space would have a pole in the right \
         half-plane (W0702), or nonlinear elements joined in series cannot be lowered.";
    "E0759", "cannot write file",
        "An output file (`-o`, `--csv`, `--svg`, `--plot`, a file `lgnc fmt` rewrites, or \
         stdout) could not be written. The message gives the operating system's reason. \
         Nothing is left half-written: a file is written to a temporary file beside it and \
         renamed over it, and `lgnc sim -o DIR` writes all of its files or none. Exit code 2.";
    "E0760", "study cannot be simulated",
        "`check` built every gear of the study at its start point; at another design point \
         (`--set`, or a point of a sweep or optimisation) a gear or the airframe may still \
         fail to build: a strut whose form changes there, or a stick-model airframe whose \
         mass configuration or sections cannot be assembled. The message says which; \
         in a study the point is infeasible with that reason.";
    "E0761", "static stroke cannot be met",
        "The study's `static_stroke` asks the struts to sit at a stroke that their static \
         springs cannot give at the static load (too stiff: the preload would have to pull; \
         no spring: nothing to preload). The message gives the numbers and the largest \
         static stroke that works.";
    "E0762", "integration failed",
        "The touchdown simulation could not be integrated: the step size fell below its \
         minimum, usually because a strut bottoms hard or the network is very stiff. Try a \
         tighter --tolerance. Exit code 3.";
    "E0763", "strut bottomed",
        "A strut reached its full stroke and the run was asked to stop there. Exit code 3.";
    "E0764", "plots could not be drawn",
        "`lgnc sim -o DIR` draws SVG plots of the run; drawing one failed (for example a \
         series with no finite values). Exit code 3.";
    "E0765", "cannot merge the shards",
        "`lgnc merge` reads the files of `lgnc opt --shard K/N` or `lgnc sweep --shard K/N`: \
         each starts with a header line (the study hash, the build, K and N, the slice of \
         each study it owns) and ends with an `end` line once complete. It merges only a \
         complete, consistent set: every K of 1..N exactly once, all from the same study \
         files and options and the same build, every point or start once. A file without \
         its `end` line comes from an interrupted run: rerun that shard with `--resume`. \
         Exit code 1.";
    "E0766", "no such error code",
        "`lgnc explain CODE` knows the codes lgnc emits; `lgnc explain` lists them. Exit \
         code 2.";
    "E0767", "command cannot run on this input",
        "The command cannot run on this (checked) input: for example an aircraft whose \
         airframe is given in modal form has no stick model for `lgnc modes`, or a study has \
         nothing for `lgnc opt` to vary. The message says which.";
    "E0768", "numerical failure",
        "A numerical step of the command failed (a modal analysis, a frequency response that \
         is not finite on the grid, no feasible point in a study). The message says which. \
         Exit code 3.";
    "E0769", "language server stopped",
        "`lgnc lsp` lost its connection to the editor (stdin closed or an I/O error on \
         stdout) before the client sent `exit`. The message gives the reason. Exit code 2.";
    "E0770", "output path is a directory",
        "An output path (`-o`, `--csv`, `--svg`, `--plot`, a file of `lgnc sim -o DIR`) names \
         a directory, or a symbolic link to one. lgnc writes files: it replaces a regular \
         file (following symbolic links and keeping the file's permissions), writes through \
         a FIFO or device such as /dev/null, and never replaces a directory. Name a file. \
         Exit code 2.";
    "E0771", "invalid lgnc.toml",
        "The project's `lgnc.toml` is not valid TOML, or its `[paths]` table holds something \
         other than `allowed_roots`, a list of strings: directories, relative to the project \
         root, from which models may also read files.\n\n    [paths]\n    \
         allowed_roots = [\"../libs\", \"/opt/gear-models\"]";
    "E0772", "cannot resume the shard",
        "`--shard K/N --resume -o FILE` continues a killed run from the whole lines of its \
         partial file (`.FILE.lgnc-partial`). It refuses a partial file whose header differs \
         from this run's: another study file or options, another build, another K/N, or \
         another SIMD path (a different kind of machine). Rerun without `--resume` to start \
         the shard over. Exit code 1.";
    "E0773", "the grid does not match the study",
        "`lgnc opt FILE --study S --from MERGED.json` runs a grid study's local refinement \
         after its grid was swept in shards and merged. The merged document must hold the \
         study's whole grid, point for point: the same variables, the same grid size and \
         the same parameter values, not interrupted. Sweep the study's current file again \
         if it changed. Exit code 1.";
    "E0790", "expression nests too deeply",
        "An expression may nest at most 512 levels deep: unary signs (`- - - x`), operators \
         inside brackets, a power whose exponent holds a sign or a variable (`a ^ -b ^ -c`). \
         A flat chain of one operator (`1 + 1 + ... + 1`, `k1 || k2 || ... || kn`, \
         `a ^ b ^ ... ^ z`) is one level however long, so long expressions are accepted; only \
         deep nesting is refused, so that no input can exhaust the stack. Remove repeated \
         signs (`- -x` is `x`), or split the expression into named constants.";
    "E0791", "network too large to expand",
        "A network is expanded into its elements for `lgnc export` (the flattened netlist) and \
         for the force law of a nonlinear network. Named networks are expanded at every use, so \
         a network built by reusing shared ones (`N1 = N0 -- N0; N2 = N1 -- N1; ...`) has 2^n \
         elements. More than 1 000 000 elements is refused before expanding. `lgnc admittance`, \
         `lgnc lower` and `lgnc check` analyse each named network once and need no expansion.";
    "E0792", "networks nest too deeply",
        "A named network may use other named networks, which use others, at most 256 levels \
         deep (`network N0 = N1 -- spring(k); network N1 = N2 -- spring(k); ...`). A deeper \
         chain is refused, and every network that uses it is left out, so that no stage \
         follows such a chain by recursion. Write a few levels of the chain as one network; \
         a network used many times at one level (`N1 = N0 -- N0`) is not limited.";
    "E0793", "admittance degree too high",
        "The admittance of a network may have degree at most 128 in s (numerator and \
         denominator). A network of springs, dampers and inerters has at most one state per \
         spring or inerter, so a real strut stays far below; nesting shared networks \
         (`N1 = N0 -- (N0 || d)`, `N2 = N1 -- (N1 || d)`, ...) doubles the degree at every \
         level. The computation stops at the limit instead of taking exponential time.";
    "W0001", "unused design variable",
        "A `vary` statement declares a design variable that no override, constraint or \
         objective of the study uses, so varying it changes nothing. Remove it, or use it, \
         e.g. in `with mlg.strut = L2(c1, b1)`.";
    "W0002", "angle without unit",
        "An angle was written without a unit, so it is read in radians (SI). `pitch = 11.3` \
         is 11.3 rad = 647 deg. Write `11.3 deg` (or `0.197 rad` to make radians explicit).";
    "W0003", "ambiguous glob import",
        "Two `use ...::*` imports bring different items with the same name. The first \
         import wins; the warning points at both. Import the one you mean by name \
         (`use std::tyres::{nlg as nlg_tyre};`) or drop one glob.";
    "W0004", "aggregate of one case",
        "A study's `aggregate = worst | mean | weighted(...)` combines the costs of several \
         landing cases (`cases = [case3, case4]`). With one case there is nothing to \
         combine: the cost is that case's. List more cases or remove `aggregate`.";
    "W0700", "element value may leave its range",
        "An element value computed from design variables (`spring(k1 - k2)`) is passive at \
         some points of the study's `vary` box and active (negative) or not finite at others. \
         The study still runs; such design points are infeasible, with that reason. Bound the \
         variables so that the value stays passive everywhere in the box.";
    "W0701", "strut transmits no force",
        "A zero element is allowed: it is an absent branch. In series it opens the chain, and \
         when that disconnects the whole strut, the gear strokes to its stops without any \
         strut force. Put the zero element in parallel, or give it a value.";
    "W0702", "network cannot be lowered",
        "A network's admittance is formed from its element values as two polynomials; \
         `lower` and the simulator realise it as a state space from the poles of the \
         denominator, after cancelling the pole–zero pairs that rounding split apart. A \
         passive network has no pole in the right half-plane, but a network of high degree or \
         with element values spread over many decades can lose the digits that place its \
         poles, and then its state space would grow without bound. Its admittance, Bode plot \
         and positive-realness check stay exact. A study that simulates such a strut is an \
         error (E0713). Simplify the network or synthesise it another way.";
    "W0750", "--set value outside its bounds",
        "`lgnc sim --set` gives a design variable a value outside its `vary` range. The \
         study is simulated at that value all the same, but an optimisation would never \
         visit it; widen the range if it should.";
    "W0751", "run warning",
        "Something during a run that does not stop it: a strut that topped out, a PSD window \
         shortened to fit the record, a study that cannot be sliced into shards.";
    "W0770", "allowed root not found",
        "An entry of `allowed_roots` in `lgnc.toml` names no directory (relative entries \
         start from the project root), so nothing can be read from it. Create the \
         directory or remove the entry.";
    "W0780", "number underflows to 0",
        "A number literal is so small that the nearest 64-bit floating-point value is 0 \
         (below about 4.9e-324; `1e-400`), so it is read as 0. A literal above the range \
         (`1e400`) is E0003. Write 0 if zero is meant, or use a unit prefix that brings the \
         value into range.";
    "W0781", "lever ratio underflows",
        "A lever scales the network behind it by the square of its ratio. A ratio below \
         about 1.5e-162 (`lever(1e-200, spring(k))`) squares to 0 in 64-bit floating point, \
         so the lever is an open circuit: no force passes. Use a larger ratio, or remove the \
         branch if no force is meant to pass.";
    "W0782", "strut pushed past its extension stop",
        "A strut's force at full extension (a gas spring's F0, a study's preload) is more \
         than its extension stop holds (`oleo(F0 = 1e9 N, ...)`): during `lgnc sim` the strut \
         was pushed past the stop by more than 5 % of its stroke. The stop is a stiff spring \
         (1e8 N/m) standing in for a rigid one, so a stroke below 0 is not physical: \
         `max_stroke` and each gear's `max_stroke` count it as 0 (a strut that never \
         compresses did not stroke), while the time series keep the model's values. The run \
         finishes (exit 0) and the warning is also in the JSON's `warnings`. Lower the \
         preload or F0.";
}

/// The code's entry, if it exists.
pub fn lookup(code: &str) -> Option<&'static Code> {
    let wanted = code.trim().to_ascii_uppercase();
    CODES.iter().find(|c| c.code == wanted)
}

/// The long text for `lgnc explain CODE`.
pub fn explain(code: &str) -> Option<String> {
    lookup(code).map(|c| format!("{}: {}\n\n{}\n", c.code, c.title, c.explanation))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_sorted() {
        for w in CODES.windows(2) {
            assert!(w[0].code < w[1].code, "{} before {}", w[0].code, w[1].code);
        }
        assert!(explain("e0200").is_some_and(|t| t.contains("dimension")));
        assert!(explain("E9999").is_none());
    }
}
