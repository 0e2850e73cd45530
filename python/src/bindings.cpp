// thermodem._core: the C++ Simulation for Python (pybind11). The Python package
// (python/thermodem/__init__.py) wraps it; docs/python.md documents the interface.
//
// Arrays of the world are numpy views of the engine's own arrays (no copy): writing into
// them changes the state. They stay valid while the Simulation lives: the grain and bond
// arrays never change their storage (a quasi-static increment redone in halves copy-assigns
// the world back). A staged run's arrays are copies: each stage has its own world.
#include "app/borehole_study.hpp"
#include "app/calibration.hpp"
#include "app/child_runs.hpp"
#include "app/installation.hpp"
#include "app/interrupt.hpp"
#include "app/progress.hpp"
#include "common/errors.hpp"
#include "measure/measurements.hpp"
#include "thermodem/simulation.hpp"

#include <atomic>
#include <csignal>
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sstream>
#include <toml++/toml.h>

namespace py = pybind11;
using namespace thermodem;

namespace {

std::atomic<bool> g_interrupted{false};

/// Also the command line's flag, which calibrations and studies poll.
void on_sigint(int) {
    g_interrupted = true;
    set_interrupt_requested(true);
}

/// SIGINT (and SIGTERM) set a flag while C++ steps without the GIL (Python's own handler cannot
/// run then); the previous handlers are back afterwards.
class SigintGuard {
  public:
    SigintGuard() {
        struct sigaction sa = {};
        sa.sa_handler = on_sigint;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &previous_int_);
        sigaction(SIGTERM, &sa, &previous_term_);
    }
    ~SigintGuard() {
        sigaction(SIGINT, &previous_int_, nullptr);
        sigaction(SIGTERM, &previous_term_, nullptr);
    }
    SigintGuard(const SigintGuard&) = delete;
    SigintGuard& operator=(const SigintGuard&) = delete;

  private:
    struct sigaction previous_int_ = {}, previous_term_ = {};
};

/// Progress and messages to stderr (verbose) or kept (messages); Ctrl-C as a stop request.
class PythonObserver final : public RunObserver {
  public:
    explicit PythonObserver(bool verbose, bool figures) : verbose_(verbose), figures_(figures) {}
    void progress(const std::string& line, double fraction) override {
        if (verbose_) line_.show(line, fraction);
    }
    void message(MessageLevel, const std::string& line) override {
        messages.push_back(line);
        if (!verbose_) return;
        line_.end();
        fmt::print(stderr, "{}\n", line);
    }
    bool stop_requested() override { return g_interrupted.load(); }
    void results_written(const std::string& out_dir, bool figures) override {
        line_.end();
        if (figures_ && figures && app::make_figures(out_dir) != 0)
            messages.push_back("warning: making the figures failed in " + out_dir);
    }
    std::vector<std::string> messages;

  private:
    bool verbose_, figures_;
    app::ProgressLine line_;
};

/// A Python callable fed each history row as a dict {column: value} (`rows`) or the time of
/// each snapshot (not `rows`); the GIL taken for it; an exception it raises ends the run and
/// reaches the caller of step/run.
class PythonOutput final : public OutputObserver {
  public:
    PythonOutput(py::function f, bool rows) : f_(std::move(f)), rows_(rows) {}
    ~PythonOutput() override {
        py::gil_scoped_acquire gil;
        f_ = py::function();
    }
    void history_row(const HistoryRow& row) override {
        if (!rows_) return;
        py::gil_scoped_acquire gil;
        py::dict values;
        for (std::size_t i = 0; i < row.columns.size(); ++i)
            values[py::str(row.columns[i])] = row.values[i];
        f_(values);
    }
    void snapshot(const SnapshotEvent& event) override {
        if (rows_) return;
        py::gil_scoped_acquire gil;
        f_(event.time);
    }

  private:
    py::function f_;
    bool rows_;
};

/// A Simulation with its observers (they must outlive the run's use of them).
struct PySimulation {
    std::unique_ptr<PythonObserver> observer;
    std::vector<std::unique_ptr<PythonOutput>> outputs;
    std::optional<Simulation> sim;

    Simulation& get() { return *sim; }
};

/// Adds a Python callback as an output of the run (refused once it has started); the
/// PySimulation keeps it alive.
void add_python_output(PySimulation& s, py::function f, bool rows) {
    auto output = std::make_unique<PythonOutput>(std::move(f), rows);
    s.get().add_output(*output); // refused once the run has started
    s.outputs.push_back(std::move(output));
}

RunOptions make_options(const std::string& out, int threads, bool resume, bool overwrite,
                        long max_steps, PythonObserver* observer) {
    RunOptions o;
    o.out_dir = out;
    o.threads = threads;
    o.resume = resume;
    o.overwrite = overwrite;
    o.max_steps = max_steps;
    o.observer = observer;
    return o;
}

/// Runs f without the GIL and with Ctrl-C as a stop request; raises KeyboardInterrupt after
/// a Ctrl-C (the run has then ended as interrupted: checkpoint written, resumable).
template <class F> auto stepping(F f) {
    g_interrupted = false;
    set_interrupt_requested(false);
    decltype(f()) result;
    {
        py::gil_scoped_release release;
        SigintGuard guard;
        result = f();
    }
    if (g_interrupted.exchange(false)) {
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
    }
    return result;
}

/// A calibration's or study's child runs handed to a Python callable (thermodem.executors:
/// it submits them to a concurrent.futures.Executor): launcher(list of dicts with name,
/// scenario, out_dir, log, threads, figures) returns their exit codes in order.
class PythonRunLauncher final : public app::RunLauncher {
  public:
    explicit PythonRunLauncher(py::object launcher) : launcher_(std::move(launcher)) {}
    std::vector<int> run(const std::vector<app::ChildRun>& runs) override {
        py::gil_scoped_acquire gil;
        py::list jobs;
        for (const app::ChildRun& r : runs) {
            py::dict job;
            job["name"] = r.name;
            job["scenario"] = r.scenario;
            job["out_dir"] = r.out_dir;
            job["log"] = r.log;
            job["threads"] = r.threads;
            job["figures"] = r.figures;
            jobs.append(job);
        }
        auto exit_codes = launcher_(jobs).cast<std::vector<int>>();
        if (exit_codes.size() != runs.size())
            throw RunError(fmt::format("the run launcher returned {} exit codes for {} runs",
                                       exit_codes.size(), runs.size()));
        return exit_codes;
    }

  private:
    py::object launcher_;
};

/// What a view keeps alive: the Simulation, whose arrays it shows; none for a staged run,
/// whose views are copies (each stage has its own world, freed when the next one starts).
py::handle view_base(py::handle self) {
    return self.cast<PySimulation&>().get().kind() == RunKind::staged ? py::handle() : self;
}

/// A (rows × cols) float64 view of a vector of fixed-size rows (Vec2, std::array<…>).
template <class Row>
py::array_t<double> matrix_view(std::vector<Row>& v, py::ssize_t cols, py::handle self) {
    const py::handle owner = view_base(self);
    static_assert(sizeof(Row) % sizeof(double) == 0);
    const auto rows = static_cast<py::ssize_t>(v.size());
    return py::array_t<double>(
        {rows, cols},
        {static_cast<py::ssize_t>(sizeof(Row)), static_cast<py::ssize_t>(sizeof(double))},
        reinterpret_cast<double*>(v.data()), owner);
}

template <class T> py::array_t<T> vector_view(std::vector<T>& v, py::handle self) {
    const py::handle owner = view_base(self);
    return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {sizeof(T)}, v.data(), owner);
}

/// The world of a started run (a resume restores its arrays at the start: views come after).
dem::World& world_of(py::handle self) {
    Simulation& sim = self.cast<PySimulation&>().get();
    stepping([&] {
        sim.start();
        return 0;
    });
    return sim.world();
}

/// f(world) with the run's world, 2D (dem::World) or 3D (dem::World3), as it stands (the run
/// is not started: scalar properties read before it). What both worlds have.
template <class F> auto on_world(py::handle self, F f) {
    Simulation& sim = self.cast<PySimulation&>().get();
    if (sim.scenario().specimen.dimension == 3) return f(sim.world3());
    return f(sim.world());
}

/// The same with the run started first (a resume restores the world's arrays at the start, so
/// views of them come after).
template <class F> auto on_started_world(py::handle self, F f) {
    Simulation& sim = self.cast<PySimulation&>().get();
    stepping([&] {
        sim.start();
        return 0;
    });
    return on_world(self, f);
}

/// A (grains × D) view of a per-grain vector array, D the run's dimension.
template <class Get> py::array_t<double> grain_rows(py::handle self, Get get) {
    return on_started_world(self, [&](auto& w) {
        auto& rows = get(w.grains());
        using Row = typename std::decay_t<decltype(rows)>::value_type;
        return matrix_view(rows, static_cast<py::ssize_t>(Row::RowsAtCompileTime), self);
    });
}

/// The world's bonds; the views of them are read-only (a bond breaks by its law only).
dem::Bonds& bonds_of(py::handle self) {
    return const_cast<dem::Bonds&>(std::as_const(world_of(self)).bonds());
}

toml::table to_toml_table(const py::dict& d, const std::string& where);
toml::array to_toml_array(const py::handle& list, const std::string& key);

/// Hands a Python value (bool, int, float, str, list/tuple, dict) as its TOML value to put.
template <class Put> void put_value(const py::handle& v, const std::string& key, Put put) {
    if (py::isinstance<py::bool_>(v))
        put(v.cast<bool>());
    else if (py::isinstance<py::int_>(v))
        put(v.cast<std::int64_t>());
    else if (py::isinstance<py::float_>(v))
        put(v.cast<double>());
    else if (py::isinstance<py::str>(v))
        put(v.cast<std::string>());
    else if (py::isinstance<py::dict>(v))
        put(to_toml_table(v.cast<py::dict>(), key));
    else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v))
        put(to_toml_array(v, key));
    else
        throw InputError(fmt::format("{}: a {} cannot be a TOML value (bool, int, float, str, "
                                     "list or dict)",
                                     key,
                                     py::str(v.get_type().attr("__name__")).cast<std::string>()));
}

toml::table to_toml_table(const py::dict& d, const std::string& where) {
    toml::table t;
    for (const auto& [k, v] : d) {
        if (!py::isinstance<py::str>(k))
            throw InputError(fmt::format("{}: a key must be a string", where));
        const std::string key = k.cast<std::string>();
        put_value(v, key, [&](auto&& x) { t.insert(key, std::forward<decltype(x)>(x)); });
    }
    return t;
}

toml::array to_toml_array(const py::handle& list, const std::string& key) {
    toml::array a;
    for (const py::handle& v : list)
        put_value(v, key, [&](auto&& x) { a.push_back(std::forward<decltype(x)>(x)); });
    return a;
}

template <class A> A read_only(A a) {
    a.attr("setflags")(py::arg("write") = false);
    return a;
}

} // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "thermodem's C++ engine (the thermodem package wraps it)";
    m.attr("version") = THERMODEM_VERSION;

    py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
    py::register_exception<RunError>(m, "RunError", PyExc_RuntimeError);

    m.def("set_program_path", &app::set_program_path,
          "the thermodem program that calibrations and studies start as child runs");
    m.def(
        "dict_to_toml",
        [](const py::dict& d) {
            std::ostringstream text;
            text << toml::toml_formatter(to_toml_table(d, "scenario"));
            return text.str() + "\n";
        },
        py::arg("scenario"), "a scenario as a dict (tomllib's form) to TOML text");
    m.def("check", &check_scenario_file, py::arg("path"),
          "builds a scenario file and describes it (InputError when it cannot be built)");

    py::class_<PySimulation>(m, "Simulation")
        .def_static(
            "from_file",
            [](const std::string& path, const std::string& out, int threads, bool resume,
               bool overwrite, long max_steps, bool verbose, bool figures) {
                auto p = std::make_unique<PySimulation>();
                p->observer = std::make_unique<PythonObserver>(verbose, figures);
                p->sim.emplace(
                    Simulation::from_file(path, make_options(out, threads, resume, overwrite,
                                                             max_steps, p->observer.get())));
                return p;
            },
            py::arg("path"), py::arg("out"), py::arg("threads") = 0, py::arg("resume") = false,
            py::arg("overwrite") = false, py::arg("max_steps") = 0, py::arg("verbose") = false,
            py::arg("figures") = false)
        .def_static(
            "from_toml",
            [](const std::string& text, const std::string& origin, const std::string& out,
               int threads, bool resume, bool overwrite, long max_steps, bool verbose,
               bool figures) {
                auto p = std::make_unique<PySimulation>();
                p->observer = std::make_unique<PythonObserver>(verbose, figures);
                p->sim.emplace(Simulation::from_toml(
                    text, origin,
                    make_options(out, threads, resume, overwrite, max_steps, p->observer.get())));
                return p;
            },
            py::arg("text"), py::arg("origin"), py::arg("out"), py::arg("threads") = 0,
            py::arg("resume") = false, py::arg("overwrite") = false, py::arg("max_steps") = 0,
            py::arg("verbose") = false, py::arg("figures") = false)
        .def("start",
             [](PySimulation& s) {
                 stepping([&] {
                     s.get().start();
                     return 0;
                 });
             })
        .def(
            "step",
            [](PySimulation& s, long n) { return stepping([&] { return s.get().step(n); }); },
            py::arg("n") = 1,
            "advances by up to n units (DEM steps, or increments of a quasi-static coupled run); "
            "returns the units done")
        .def(
            "run", [](PySimulation& s) { return stepping([&] { return s.get().run(); }); },
            "steps to the end and writes the results; returns the exit code (0, or 4 when "
            "interrupted)")
        .def(
            "finish", [](PySimulation& s) { return stepping([&] { return s.get().finish(); }); },
            "writes the results where the run stands (a run not at its end: as interrupted, "
            "resumable)")
        .def(
            "on_history_row",
            [](PySimulation& s, py::function f) { add_python_output(s, std::move(f), true); },
            py::arg("callback"),
            "calls callback(row) at each history row (row: dict column -> value), in every "
            "stage; before the run starts (a step or an array view starts it); the callback "
            "must not step the simulation")
        .def(
            "on_snapshot",
            [](PySimulation& s, py::function f) { add_python_output(s, std::move(f), false); },
            py::arg("callback"),
            "calls callback(time_s) at each snapshot time (after the run's VTK files of it), in "
            "every stage; before the run starts; the callback may read the views, not step")
        .def_property_readonly("finished", [](PySimulation& s) { return s.get().finished(); })
        .def_property_readonly(
            "stop_reason",
            [](PySimulation& s) { return std::string(to_string(s.get().stop_reason())); })
        .def_property_readonly(
            "kind", [](PySimulation& s) { return std::string(to_string(s.get().kind())); })
        .def_property_readonly("step_unit",
                               [](PySimulation& s) { return std::string(s.get().step_unit()); })
        .def_property_readonly("out_dir", [](PySimulation& s) { return s.get().options().out_dir; })
        .def_property_readonly("scenario_file",
                               [](PySimulation& s) { return s.get().scenario().file; })
        .def_property_readonly("messages", [](PySimulation& s) { return s.observer->messages; })
        // --- the world ---
        .def_property_readonly(
            "dimension", [](PySimulation& s) { return s.get().scenario().specimen.dimension; },
            "2 (sphero-polygons) or 3 (sphero-polyhedra, [specimen] dimension = 3)")
        .def_property_readonly(
            "step_count",
            [](py::handle self) { return on_world(self, [](auto& w) { return w.step_count(); }); })
        .def_property_readonly(
            "time",
            [](py::handle self) { return on_world(self, [](auto& w) { return w.time(); }); },
            "the DEM world's simulated time (s)")
        .def_property_readonly(
            "thermal_time", [](PySimulation& s) { return s.get().thermal_time(); },
            "a coupled run's thermal time (s); NaN otherwise")
        .def_property_readonly("time_step",
                               [](py::handle self) {
                                   return on_world(self,
                                                   [](auto& w) { return w.config().time_step; });
                               })
        .def_property_readonly("grain_count",
                               [](py::handle self) {
                                   return on_world(self, [](auto& w) { return w.grains().size(); });
                               })
        .def_property_readonly("bond_count",
                               [](py::handle self) {
                                   return on_world(self, [](auto& w) { return w.bonds().size(); });
                               })
        .def_property_readonly("bonds_intact",
                               [](py::handle self) {
                                   return on_world(self, [](auto& w) { return w.bonds_intact(); });
                               })
        .def_property_readonly(
            "positions",
            [](py::handle self) {
                return grain_rows(
                    self, [](auto& g) -> auto& { return g.position; });
            },
            "mass centres (grains x 2 or 3) (m)")
        .def_property_readonly(
            "velocities",
            [](py::handle self) {
                return grain_rows(
                    self, [](auto& g) -> auto& { return g.velocity; });
            },
            "(grains x 2 or 3) (m/s)")
        .def_property_readonly(
            "forces",
            [](py::handle self) {
                return grain_rows(
                    self, [](auto& g) -> auto& { return g.force; });
            },
            "net interaction force of the last step (grains x 2 or 3) (N)")
        .def_property_readonly(
            "angles",
            [](py::handle self) { return vector_view(world_of(self).grains().orientation, self); })
        .def_property_readonly("angular_velocities",
                               [](py::handle self) {
                                   return vector_view(world_of(self).grains().angular_velocity,
                                                      self);
                               })
        .def_property_readonly(
            "torques",
            [](py::handle self) { return vector_view(world_of(self).grains().torque, self); })
        .def_property_readonly(
            "temperatures",
            [](py::handle self) { return vector_view(world_of(self).grains().temperature, self); })
        .def_property_readonly(
            "masses",
            [](py::handle self) { return vector_view(world_of(self).grains().mass, self); })
        .def_property_readonly(
            "materials",
            [](py::handle self) { return vector_view(world_of(self).grains().material, self); })
        .def_property_readonly(
            "bond_grains",
            [](py::handle self) {
                const dem::Bonds& b = bonds_of(self);
                py::array_t<int> out({static_cast<py::ssize_t>(b.size()), py::ssize_t{2}});
                auto o = out.mutable_unchecked<2>();
                for (int i = 0; i < b.size(); ++i)
                    o(i, 0) = b.grain_a[i], o(i, 1) = b.grain_b[i];
                return out;
            })
        .def_property_readonly(
            "bond_broken",
            [](py::handle self) { return read_only(vector_view(bonds_of(self).broken, self)); })
        .def_property_readonly(
            "bond_forces",
            [](py::handle self) {
                auto& f = bonds_of(self).force; // per bond: 2 Gauss points × (fx, fy)
                const auto rows = static_cast<py::ssize_t>(f.size());
                return read_only(py::array_t<double>(
                    {rows, py::ssize_t{2}, py::ssize_t{2}},
                    {static_cast<py::ssize_t>(sizeof(f[0])), static_cast<py::ssize_t>(sizeof(Vec2)),
                     static_cast<py::ssize_t>(sizeof(double))},
                    reinterpret_cast<double*>(f.data()), view_base(self)));
            },
            "force on grain b at each of the two Gauss points of each bond (N), (bonds, 2, 2)")
        .def(
            "grain_stresses",
            [](PySimulation& s) {
                const std::vector<Mat2> st = measure::grain_stresses(s.get().world());
                py::array_t<double> out(
                    {static_cast<py::ssize_t>(st.size()), py::ssize_t{2}, py::ssize_t{2}});
                auto o = out.mutable_unchecked<3>();
                for (std::size_t g = 0; g < st.size(); ++g)
                    for (int i = 0; i < 2; ++i)
                        for (int j = 0; j < 2; ++j)
                            o(g, i, j) = st[g](i, j);
                return out;
            },
            "Love–Weber stress of each grain (Pa), a copy (grains, 2, 2)")
        .def(
            "group", [](PySimulation& s, const std::string& name) { return s.get().group(name); },
            py::arg("name"), "the grains of a [[group]]")
        .def(
            "prescribe_velocity",
            [](PySimulation& s, const std::vector<int>& grains, std::optional<double> vx,
               std::optional<double> vy, std::optional<double> omega) {
                dem::World& w = s.get().world();
                std::uint8_t mask = 0;
                if (vx) mask |= dem::kPrescribeX;
                if (vy) mask |= dem::kPrescribeY;
                if (omega) mask |= dem::kPrescribeRotation;
                for (int g : grains) {
                    if (g < 0 || g >= w.grains().size())
                        throw InputError(fmt::format("prescribe_velocity: no grain {}", g));
                    w.set_prescription(g, mask, Vec2(vx.value_or(0.0), vy.value_or(0.0)),
                                       omega.value_or(0.0));
                }
            },
            py::arg("grains"), py::arg("vx") = py::none(), py::arg("vy") = py::none(),
            py::arg("omega") = py::none(),
            "prescribes the velocity components given (m/s, rad/s) of these grains; the others "
            "become free")
        .def_property_readonly("platen_names",
                               [](PySimulation& s) {
                                   std::vector<std::string> names;
                                   for (const dem::Platen& p : s.get().world().platens())
                                       names.push_back(p.name);
                                   return names;
                               })
        .def(
            "set_platen_velocity",
            [](PySimulation& s, const std::string& name, double vx, double vy) {
                dem::World& w = s.get().world();
                for (std::size_t p = 0; p < w.platens().size(); ++p)
                    if (w.platens()[p].name == name) {
                        w.set_platen_velocity(static_cast<int>(p), Vec2(vx, vy));
                        return;
                    }
                throw InputError(fmt::format("set_platen_velocity: no platen '{}'", name));
            },
            py::arg("name"), py::arg("vx"), py::arg("vy"));

    m.def(
        "calibrate",
        [](const std::string& path, const std::string& out, int jobs, bool verbose, bool figures,
           const py::object& launcher, int threads) {
            const app::CalibrationSpec spec = app::load_calibration(path);
            PythonRunLauncher python_launcher(launcher);
            app::CalibrationOptions options{out, jobs, verbose, figures, nullptr, threads};
            if (!launcher.is_none()) options.launcher = &python_launcher;
            return stepping([&] { return app::run_calibration(spec, options); });
        },
        py::arg("path"), py::arg("out"), py::arg("jobs") = 2, py::arg("verbose") = false,
        py::arg("figures") = true, py::arg("launcher") = py::none(), py::arg("threads") = 1);
    m.def(
        "study_borehole",
        [](const std::string& homogeneous, const std::string& heterogeneous, const std::string& out,
           std::vector<long> seeds, int jobs, bool verbose, const py::object& launcher,
           int threads) {
            app::BoreholeStudyOptions o;
            o.homogeneous = homogeneous;
            o.heterogeneous = heterogeneous;
            o.out_dir = out;
            o.seeds = std::move(seeds);
            o.jobs = jobs;
            o.progress = verbose;
            o.run_threads = threads;
            PythonRunLauncher python_launcher(launcher);
            if (!launcher.is_none()) o.launcher = &python_launcher;
            return stepping([&] { return app::run_borehole_study(o); });
        },
        py::arg("homogeneous"), py::arg("heterogeneous"), py::arg("out"),
        py::arg("seeds") = std::vector<long>{1}, py::arg("jobs") = 2, py::arg("verbose") = false,
        py::arg("launcher") = py::none(), py::arg("threads") = 1);
    m.def(
        "interrupt_requested", [] { return interrupt_requested(); },
        "true once Ctrl-C (SIGINT) or SIGTERM asked the calibration or study in progress to stop");
}
