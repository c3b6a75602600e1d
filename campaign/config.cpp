#include "campaign/config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "io/sha256.hpp"
#include "io/aggregate_reader.hpp"
#include "engine/core/errors.hpp"
#include "engine/setup/bpca.hpp"

namespace dem::campaign {
namespace {

using nlohmann::json;

constexpr double seconds_per_us = 1e-6;  ///< snapshots.every_us
constexpr double seconds_per_ps = 1e-12;
/// The most values one range sweep may expand to, and the most tasks a campaign may have
/// (the campaign file holds every row from the start).
constexpr int max_sweep_count = 100'000;
constexpr std::int64_t max_tasks = 100'000'000;

std::string number_text(double value) { return json_number_text(value); }

bool is_name(const std::string& text) {
    if (text.empty()) return false;
    return std::all_of(text.begin(), text.end(), [](char ch) {
        return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
               ch == '_' || ch == '-' || ch == '.';
    });
}

/** Reads one JSON document into a CampaignConfig with the shared JsonReader; the sweeps, the
 *  models and the document's own layout are the campaign's. */
class Reader : public JsonReader {
public:
    /// Where a relative aggregate file path starts: the config file's folder.
    std::filesystem::path base_folder;

    /// One side of `aggregates`: {"kind", "n"} or {"file"[, "sha256"]}, read and checked
    /// against `material` (files are read here, so every problem shows before any work).
    void read_aggregate_side(const json& object, const std::string& pointer,
                             const Material& material, AggregateSpec& out) {
        if (!object.is_object()) {
            fail(pointer, &object,
                 "it must be {\"kind\": \"bpca\"|\"bcca\"|\"bam1\"|\"bam2\", \"n\": N} or "
                 "{\"file\": PATH}");
            return;
        }
        if (object.contains("file")) {
            only_keys(object, pointer, {"file", "sha256"});
            std::string path;
            if (!read_string(object, pointer, "file", true, path)) return;
            std::string recorded;
            read_string(object, pointer, "sha256", false, recorded);
            std::filesystem::path resolved(path);
            if (resolved.is_relative()) resolved = base_folder / resolved;
            std::error_code ec;
            const std::filesystem::path absolute = std::filesystem::absolute(resolved, ec);
            out.file = (ec ? resolved : absolute).lexically_normal().string();
            try {
                AggregateFileContents read =
                    read_aggregate_file(out.file, MaterialConstants::from(material));
                if (!recorded.empty() && recorded != read.sha256) {
                    fail(pointer + "/sha256", &object.at("sha256"),
                         "the file " + out.file + " now has SHA-256 " + read.sha256 +
                             ": it changed since the campaign was created, so its tasks would "
                             "not collide the aggregate they started with; restore the file");
                    return;
                }
                out.sha256 = read.sha256;
                out.n = static_cast<std::int64_t>(read.positions.size());
                out.positions = std::move(read.positions);
            } catch (const ConfigError& e) {
                fail(pointer + "/file", &object.at("file"), e.what());
            }
            return;
        }
        only_keys(object, pointer, {"kind", "n"});
        std::string kind_name = "bpca";
        if (read_string(object, pointer, "kind", true, kind_name)) {
            if (const auto kind = aggregate_kind_from_name(kind_name)) {
                out.kind = *kind;
            } else {
                fail(pointer + "/kind", &object.at("kind"),
                     "it must be one of " + aggregate_kind_names());
            }
        }
        if (read_integer(object, pointer, "n", true, out.n)) {
            const auto problem =
                out.n >= 1 ? aggregate_size_problem(out.kind, static_cast<std::size_t>(out.n))
                           : std::optional<std::string>("it must be an integer >= 1");
            if (problem) fail(pointer + "/n", &object.at("n"), *problem);
        }
    }

    /// {"target": A, "projectile": B} at `pointer`, each side read by read_aggregate_side.
    void read_pair(const json& a, const std::string& pointer, const Material& material,
                   AggregateSpec& target, AggregateSpec& projectile) {
        if (!a.is_object()) {
            fail(pointer, &a, "it must be {\"target\": {...}, \"projectile\": {...}}");
            return;
        }
        only_keys(a, pointer, {"target", "projectile"});
        if (const json* t = member(a, pointer, "target", true)) {
            read_aggregate_side(*t, pointer + "/target", material, target);
        }
        if (const json* p = member(a, pointer, "projectile", true)) {
            read_aggregate_side(*p, pointer + "/projectile", material, projectile);
        }
    }

    void read_aggregates(const json& doc, CampaignConfig& c) {
        const json* a = member(doc, "", "aggregates", false);
        if (!a) {
            c.target.n = c.n_tot / 2;
            c.projectile.n = c.n_tot - c.n_tot / 2;
            return;
        }
        c.aggregates_given = true;
        if (!a->is_object()) {
            fail("/aggregates", a, "it must be {\"target\": {...}, \"projectile\": {...}}");
            return;
        }
        read_pair(*a, "/aggregates", c.material, c.target, c.projectile);
        const std::int64_t sum = c.target.n + c.projectile.n;
        if (doc.contains("n_tot") && c.n_tot != sum && c.target.n > 0 && c.projectile.n > 0) {
            fail("/n_tot", &doc.at("n_tot"),
                 "it must equal N_tar + N_pro = " + std::to_string(sum) +
                     " of `aggregates` (or be left out)");
        }
        c.n_tot = sum;
    }

    void read_sweep(const json& object, const char* key, Sweep& out) {
        const std::string pointer = std::string("/") + key;
        const json* v = member(object, "", key, true);
        if (!v) return;
        if (v->is_array()) {
            out.kind = Sweep::Kind::List;
            out.list.clear();
            for (std::size_t i = 0; i < v->size(); ++i) {
                const json& item = (*v)[i];
                if (!item.is_number()) {
                    fail(pointer + "/" + std::to_string(i), &item, "it must be a number");
                    broken.insert(pointer);  // later indices would no longer match the JSON
                    continue;
                }
                out.list.push_back(item.get<double>());
            }
            return;
        }
        if (!v->is_object()) {
            fail(pointer, v,
                 "it must be a list of numbers, {\"from\", \"to\", \"count\"} or "
                 "{\"log10_from\", \"log10_to\", \"count\"}");
            return;
        }
        const bool log10 = v->contains("log10_from") || v->contains("log10_to");
        out.kind = log10 ? Sweep::Kind::Log10 : Sweep::Kind::Linear;
        if (log10) {
            only_keys(*v, pointer, {"log10_from", "log10_to", "count"});
            read_number(*v, pointer, "log10_from", true, out.from);
            read_number(*v, pointer, "log10_to", true, out.to);
        } else {
            only_keys(*v, pointer, {"from", "to", "count"});
            read_number(*v, pointer, "from", true, out.from);
            read_number(*v, pointer, "to", true, out.to);
        }
        read_integer(*v, pointer, "count", true, out.count);
        if (broken.count(pointer + "/from") || broken.count(pointer + "/to") ||
            broken.count(pointer + "/log10_from") || broken.count(pointer + "/log10_to") ||
            broken.count(pointer + "/count")) {
            broken.insert(pointer);
        }
    }

    /// `friction` and the per-mode keys of a model (config.hpp): a mode is true, false or a
    /// multiplier; an unnamed mode takes friction's value, or 0 without friction.
    void read_tangential_modes(const json& item, const std::string& pointer,
                               TangentialModes& out) {
        bool friction = false;
        const bool has_friction = item.contains("friction");
        if (has_friction) read_bool(item, pointer, "friction", true, friction);
        const double fallback = friction ? 1.0 : 0.0;
        bool any_mode = false;
        auto mode = [&](const char* key, double& multiplier) {
            multiplier = fallback;
            const json* v = member(item, pointer, key, false);
            if (!v) return;
            any_mode = true;
            if (v->is_boolean()) {
                multiplier = v->get<bool>() ? 1.0 : 0.0;
            } else if (v->is_number()) {
                multiplier = v->get<double>();
            } else {
                fail(pointer + "/" + key, v,
                     "it must be true, false or a stiffness multiplier >= 0 (1 = Wada et al. "
                     "2007)");
            }
        };
        mode("rolling", out.rolling);
        mode("sliding", out.sliding);
        mode("twisting", out.twisting);
        if (!has_friction && !any_mode) {
            fail(pointer + "/friction", nullptr,
                 "a model needs \"friction\" (true/false) or at least one of \"rolling\", "
                 "\"sliding\", \"twisting\"");
        }
    }

    void read_model(const json& item, const std::string& pointer, const Material& base,
                    ModelConfig& out) {
        if (!item.is_object()) {
            fail(pointer, &item,
                 "a model must be an object {\"name\", \"friction\", \"t_vis_ps\"[, "
                 "\"material\"]}");
            return;
        }
        only_keys(item, pointer, {"name", "friction", "rolling", "sliding", "twisting",
                                  "t_vis_ps", "material", "aggregates"});
        read_string(item, pointer, "name", true, out.name);
        read_tangential_modes(item, pointer, out.tangential);
        read_number(item, pointer, "t_vis_ps", true, out.t_vis_ps);
        out.material = base;
        if (const json* m = member(item, pointer, "material", false)) {
            out.material = read_material(*m, pointer + "/material", base);
        }
        if (const json* a = member(item, pointer, "aggregates", false)) {
            out.own_aggregates = true;
            read_pair(*a, pointer + "/aggregates", out.material, out.target, out.projectile);
        }
    }

    CampaignConfig read(const json& doc) {
        CampaignConfig c;
        if (!doc.is_object()) {
            fail("", &doc, "a campaign config must be a JSON object");
            return c;
        }
        only_keys(doc, "",
                  {"name", "description", "n_tot", "aggregates", "seed", "realizations",
                   "material", "models",
                   "v_col_m_s", "b_off2", "time_step_tc", "clamp_dissipation",
                   "restore_event_overshoot", "end", "threads_per_worker",
                   "max_attempts", "max_steps", "max_energy_error", "snapshots"});
        read_string(doc, "", "name", true, c.name);
        read_string(doc, "", "description", false, c.description);
        read_integer(doc, "", "n_tot", !doc.contains("aggregates"), c.n_tot);
        read_integer(doc, "", "seed", true, c.seed);
        read_integer(doc, "", "realizations", false, c.realizations);
        if (const json* m = member(doc, "", "material", false)) {
            c.material = read_material(*m, "/material", Material::ice());
        }
        if (const json* models = member(doc, "", "models", true)) {
            if (!models->is_array()) {
                fail("/models", models, "it must be a list of models");
            } else {
                c.models.resize(models->size());
                for (std::size_t i = 0; i < models->size(); ++i) {
                    read_model((*models)[i], "/models/" + std::to_string(i), c.material,
                               c.models[i]);
                }
            }
        }
        read_aggregates(doc, c);
        for (ModelConfig& m : c.models) {
            if (m.own_aggregates) continue;
            m.target = c.target;
            m.projectile = c.projectile;
        }
        read_sweep(doc, "v_col_m_s", c.v_col_m_s);
        read_sweep(doc, "b_off2", c.b_off2);
        read_engine_settings(*this, doc, c.engine);
        read_integer(doc, "", "threads_per_worker", false, c.threads_per_worker);
        read_integer(doc, "", "max_attempts", false, c.max_attempts);
        read_integer(doc, "", "max_steps", false, c.max_steps);
        read_number(doc, "", "max_energy_error", false, c.max_energy_error);
        if (const json* s = member(doc, "", "snapshots", false)) {
            if (!s->is_object()) {
                fail("/snapshots", s, "it must be an object {\"tasks\": [ids], \"every_us\"}");
            } else {
                only_keys(*s, "/snapshots", {"tasks", "every_us"});
                if (const json* t = member(*s, "/snapshots", "tasks", false)) {
                    if (!t->is_array()) {
                        fail("/snapshots/tasks", t, "it must be a list of task ids");
                    } else {
                        for (std::size_t i = 0; i < t->size(); ++i) {
                            std::int64_t id = -1;
                            const std::size_t before = problems.size();
                            read_integer_value((*t)[i], "/snapshots/tasks/" + std::to_string(i),
                                               id);
                            if (problems.size() == before) {
                                c.snapshots.tasks.push_back(id);
                            } else {
                                broken.insert("/snapshots/tasks");
                            }
                        }
                    }
                }
                read_number(*s, "/snapshots", "every_us", false, c.snapshots.every_us);
            }
        }
        return c;
    }
};

/// Problems of one sweep's values (`what` names the axis in the rule).
/// `v_max` bounds a velocity axis [m s^-1] (max_v_col_m_s of the softest model material).
void sweep_problems(const Sweep& sweep, const std::string& pointer, bool is_velocity,
                    double v_max, std::vector<ConfigProblem>& out) {
    const auto value_rule = [&](double x) -> std::string {
        if (!std::isfinite(x)) return "it must be finite";
        if (is_velocity && !(x > 0.0)) return "a collision velocity must be > 0 m/s";
        if (is_velocity && x > v_max) {
            return "a collision velocity must be <= " + number_text(v_max) +
                   " m/s, the sound speed sqrt(E/rho) of the models' material: a faster impact "
                   "is a shock the contact model does not describe";
        }
        if (!is_velocity && !(x >= 0.0 && x <= 1.0)) return "B_off^2 must lie in [0, 1]";
        return "";
    };
    if (sweep.kind == Sweep::Kind::List) {
        if (sweep.list.empty()) {
            out.push_back({pointer, "[]", "the list must hold at least one value"});
            return;
        }
        for (std::size_t i = 0; i < sweep.list.size(); ++i) {
            const std::string rule = value_rule(sweep.list[i]);
            if (!rule.empty()) {
                out.push_back(
                    {pointer + "/" + std::to_string(i), number_text(sweep.list[i]), rule});
            } else if (i > 0 && !(sweep.list[i] > sweep.list[i - 1])) {
                out.push_back({pointer + "/" + std::to_string(i), number_text(sweep.list[i]),
                               "the values must be strictly ascending (previous: " +
                                   number_text(sweep.list[i - 1]) + ")"});
            }
        }
        return;
    }
    const bool log10 = sweep.kind == Sweep::Kind::Log10;
    const std::string from_key = log10 ? "/log10_from" : "/from";
    const std::string to_key = log10 ? "/log10_to" : "/to";
    if (sweep.count < 1 || sweep.count > max_sweep_count) {
        out.push_back({pointer + "/count", std::to_string(sweep.count),
                       "it must lie in [1, " + std::to_string(max_sweep_count) + "]"});
        return;
    }
    if (!std::isfinite(sweep.from) || !std::isfinite(sweep.to) ||
        (log10 && (std::abs(sweep.from) > 300 || std::abs(sweep.to) > 300))) {
        out.push_back(
            {pointer, sweep.to_json().dump(), "the ends must be finite (|log10| <= 300)"});
        return;
    }
    if (sweep.count == 1 && sweep.from != sweep.to) {
        out.push_back({pointer + to_key, number_text(sweep.to),
                       "with count = 1 the range is one value: set " + to_key.substr(1) + " = " +
                           from_key.substr(1) + " or use a list"});
    }
    if (sweep.count > 1 && !(sweep.to > sweep.from)) {
        out.push_back({pointer + to_key, number_text(sweep.to),
                       "it must be > " + from_key.substr(1) + " = " + number_text(sweep.from) +
                           " (the values are strictly ascending)"});
    }
    const std::vector<double> values = sweep.values();
    for (const std::size_t end : {std::size_t{0}, values.size() - 1}) {
        const std::string rule = value_rule(values[end]);
        if (!rule.empty()) {
            out.push_back({pointer + (end == 0 ? from_key : to_key),
                           number_text(end == 0 ? sweep.from : sweep.to),
                           rule + (log10 ? " (the value is 10^" +
                                               number_text(end == 0 ? sweep.from : sweep.to) +
                                               " = " + number_text(values[end]) + ")"
                                         : "")});
        }
    }
}

json sweep_json_numbers(const std::vector<double>& values) {
    json out = json::array();
    for (const double v : values) out.push_back(v);
    return out;
}

}  // namespace

std::vector<double> Sweep::values() const {
    if (kind == Kind::List) return list;
    std::vector<double> out;
    if (count < 1) return out;
    out.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
        const double x =
            count == 1 ? from
                       : (from * static_cast<double>(count - 1 - i) + to * static_cast<double>(i)) /
                             static_cast<double>(count - 1);
        out.push_back(kind == Kind::Log10 ? std::pow(10.0, x) : x);
    }
    return out;
}

nlohmann::json Sweep::to_json() const {
    switch (kind) {
        case Kind::List: return sweep_json_numbers(list);
        case Kind::Linear: return {{"from", from}, {"to", to}, {"count", count}};
        case Kind::Log10: return {{"log10_from", from}, {"log10_to", to}, {"count", count}};
    }
    return nullptr;
}

TaskGrid CampaignConfig::grid() const {
    return TaskGrid{realizations, static_cast<int>(models.size()),
                    static_cast<int>(v_col_m_s.values().size()),
                    static_cast<int>(b_off2.values().size())};
}

std::vector<ConfigProblem> CampaignConfig::problems() const {
    std::vector<ConfigProblem> out;
    const auto add = [&](std::string pointer, std::string value, std::string rule) {
        out.push_back({std::move(pointer), std::move(value), std::move(rule)});
    };
    const auto finite_positive = [&](const char* pointer, double value, const char* rule) {
        if (!(std::isfinite(value) && value > 0.0)) add(pointer, number_text(value), rule);
    };
    if (!is_name(name)) {
        add("/name", json(name).dump(),
            "it must be a non-empty name of letters, digits, '_', '-' and '.'");
    }
    if (aggregates_given) {
        for (const auto& [side, spec] : {std::pair{"target", &target}, std::pair{"projectile", &projectile}}) {
            if (spec->n < 1) {
                add(std::string("/aggregates/") + side, std::to_string(spec->n),
                    "the side needs at least one monomer");
            }
            if (!spec->from_file()) continue;
            for (std::size_t i = 0; i < models.size(); ++i) {
                if (models[i].own_aggregates) continue;  // its sides are checked on reading
                MaterialConstants file_material{}, m{};
                try {
                    file_material = MaterialConstants::from(material);
                    m = MaterialConstants::from(models[i].material);
                } catch (const ConfigError&) {
                    continue;  // a non-physical material is reported on its own
                }
                if (m.input.radius != file_material.input.radius ||
                    m.equilibrium_compression != file_material.equilibrium_compression) {
                    add("/models/" + std::to_string(i) + "/material",
                        material_to_json(models[i].material).dump(),
                        std::string("the ") + side + " is read from " + spec->file +
                            ", built for r1 and delta0 of the campaign material; a model may "
                            "not change them (build the side instead, or use one campaign per "
                            "material)");
                }
            }
        }
    } else if (n_tot < 2 || n_tot % 2 != 0) {
        add("/n_tot", std::to_string(n_tot),
            "it must be an even integer >= 2 (N_tar = N_pro = n_tot/2)");
    } else if (static_cast<std::size_t>(n_tot / 2) > max_bpca_particles) {
        add("/n_tot", std::to_string(n_tot),
            "n_tot/2 must be <= " + std::to_string(max_bpca_particles) +
                " (the BPCA builder's limit)");
    }
    if (realizations < 1) add("/realizations", std::to_string(realizations), "it must be >= 1");
    try {
        material.validate();
    } catch (const ConfigError& e) {
        add("/material", material_to_json(material).dump(), e.what());
    }
    if (models.empty()) add("/models", "[]", "the list must hold at least one model");
    std::set<std::string> names;
    for (std::size_t i = 0; i < models.size(); ++i) {
        const ModelConfig& m = models[i];
        const std::string at = "/models/" + std::to_string(i);
        if (!is_name(m.name)) {
            add(at + "/name", json(m.name).dump(),
                "it must be a non-empty name of letters, digits, '_', '-' and '.'");
        } else if (!names.insert(m.name).second) {
            add(at + "/name", json(m.name).dump(), "model names must be unique (it appears twice)");
        }
        if (!(std::isfinite(m.t_vis_ps) && m.t_vis_ps >= 0.0)) {
            add(at + "/t_vis_ps", number_text(m.t_vis_ps), "T_vis must be finite and >= 0 ps");
        }
        for (const auto& [key, multiplier] :
             {std::pair{"rolling", m.tangential.rolling}, std::pair{"sliding", m.tangential.sliding},
              std::pair{"twisting", m.tangential.twisting}}) {
            if (!(std::isfinite(multiplier) && multiplier >= 0.0)) {
                add(at + "/" + key, number_text(multiplier),
                    "a stiffness multiplier must be finite and >= 0 (1 = Wada et al. 2007, 0 = "
                    "the spring off)");
            }
        }
        try {
            m.material.validate();
        } catch (const ConfigError& e) {
            add(at + "/material", material_to_json(m.material).dump(), e.what());
        }
        if (m.own_aggregates) {
            const std::int64_t sum = m.target.n + m.projectile.n;
            const std::string split =
                std::to_string(m.target.n) + " + " + std::to_string(m.projectile.n);
            if (m.target.n < 1 || m.projectile.n < 1) {
                add(at + "/aggregates", split, "each side needs at least one monomer");
            } else if (sum != n_tot) {
                add(at + "/aggregates", split,
                    "N_tar + N_pro = " + std::to_string(sum) + " must equal the campaign's n_tot = " +
                        std::to_string(n_tot) +
                        ": every collision of a campaign has the same N_tot (its fragment "
                        "tables are sized by it); vary the split, or run one campaign per N_tot");
            }
        }
    }
    double v_max = models.empty() ? max_v_col_m_s(material) : HUGE_VAL;
    for (const ModelConfig& m : models) v_max = std::min(v_max, max_v_col_m_s(m.material));
    sweep_problems(v_col_m_s, "/v_col_m_s", true, v_max, out);
    sweep_problems(b_off2, "/b_off2", false, 1.0, out);
    engine_settings_problems(engine, out);
    if (threads_per_worker < 0 || threads_per_worker > max_threads) {
        add("/threads_per_worker", std::to_string(threads_per_worker),
            "it must be >= 0 (0 = the OpenMP default) and <= " + std::to_string(max_threads));
    }
    if (max_attempts < 1) add("/max_attempts", std::to_string(max_attempts), "it must be >= 1");
    if (max_steps < 0) add("/max_steps", std::to_string(max_steps), "it must be >= 0 (0 = no cap)");
    finite_positive("/max_energy_error", max_energy_error,
                    "the bound on energy_error_rel must be finite and > 0");
    finite_positive("/snapshots/every_us", snapshots.every_us,
                    "the frame interval must be finite and > 0 us");
    const auto sweep_ok = [](const Sweep& sweep) {
        return sweep.kind == Sweep::Kind::List ||
               (sweep.count >= 1 && sweep.count <= max_sweep_count);
    };
    if (!sweep_ok(v_col_m_s) || !sweep_ok(b_off2) || realizations < 1) return out;
    const std::int64_t tasks = grid().n_tasks();
    if (tasks > max_tasks) {
        add("/realizations", std::to_string(realizations),
            "realizations x models x v_col x B^2 = " + std::to_string(tasks) + " tasks; at most " +
                std::to_string(max_tasks) + " fit one campaign file");
    }
    for (std::size_t i = 0; i < snapshots.tasks.size() && tasks > 0; ++i) {  // 0: reported above
        const std::int64_t id = snapshots.tasks[i];
        const std::string at = "/snapshots/tasks/" + std::to_string(i);
        if (id < 0 || id >= tasks) {
            add(at, std::to_string(id),
                "a task id must lie in [0, " + std::to_string(tasks) + ") for this grid");
        } else if (i > 0 && id <= snapshots.tasks[i - 1]) {
            add(at, std::to_string(id), "task ids must be strictly ascending");
        }
    }
    return out;
}

void CampaignConfig::validate() const {
    const auto found = problems();
    if (!found.empty()) throw_config_problems("campaign config", name, found);
}

CampaignConfig parse_config(const nlohmann::json& document, std::string_view source) {
    Reader reader;
    std::error_code ec;
    if (!source.empty() && std::filesystem::is_regular_file(std::string(source), ec)) {
        reader.base_folder = std::filesystem::path(std::string(source)).parent_path();
    }
    CampaignConfig config = reader.read(document);
    if (document.is_object()) reader.add_value_problems(config.problems());
    if (!reader.problems.empty()) throw_config_problems("campaign config", source, reader.problems);
    return config;
}

CampaignConfig parse_config_text(std::string_view text, std::string_view source) {
    return parse_config(parse_json_text(text, "campaign config", source), source);
}

CampaignConfig load_config(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw ConfigError("campaign config '" + path +
                          "' cannot be read (missing or no permission)");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_config_text(text.str(), path);
}

namespace {

/// One side in the canonical form: {"file", "sha256"} or {"kind", "n"}.
json side_json(const AggregateSpec& a) {
    if (a.from_file()) return json{{"file", a.file}, {"sha256", a.sha256}};
    return json{{"kind", std::string(aggregate_kind_name(a.kind))}, {"n", a.n}};
}

}  // namespace

nlohmann::json canonical_json(const CampaignConfig& c) {
    json models = json::array();
    for (const auto& m : c.models) {
        json model = {{"name", m.name},
                      {"friction", m.tangential.any()},
                      {"t_vis_ps", m.t_vis_ps},
                      {"material", material_to_json(m.material)}};
        if (!m.tangential.is_shorthand()) {
            model["rolling"] = m.tangential.rolling;
            model["sliding"] = m.tangential.sliding;
            model["twisting"] = m.tangential.twisting;
        }
        if (m.own_aggregates) {
            model["aggregates"] = {{"target", side_json(m.target)},
                                   {"projectile", side_json(m.projectile)}};
        }
        models.push_back(model);
    }
    json tasks = json::array();
    for (const auto id : c.snapshots.tasks) tasks.push_back(id);
    json out = {{"name", c.name},
            {"description", c.description},
            {"n_tot", c.n_tot},
            {"seed", c.seed},
            {"realizations", c.realizations},
            {"material", material_to_json(c.material)},
            {"models", models},
            {"v_col_m_s", c.v_col_m_s.to_json()},
            {"b_off2", c.b_off2.to_json()},
            {"threads_per_worker", c.threads_per_worker},
            {"max_attempts", c.max_attempts},
            {"max_steps", c.max_steps},
            {"max_energy_error", c.max_energy_error},
            {"snapshots", {{"tasks", tasks}, {"every_us", c.snapshots.every_us}}}};
    if (c.aggregates_given) {
        out["aggregates"] = {{"target", side_json(c.target)},
                             {"projectile", side_json(c.projectile)}};
    }
    add_engine_settings_json(c.engine, out);
    return out;
}

std::string AggregateSpec::identity() const {
    if (from_file()) return "file " + sha256;
    return std::string(aggregate_kind_name(kind)) + " " + std::to_string(n);
}

AggregateSource AggregateSpec::source() const {
    AggregateSource s;
    s.kind = kind;
    s.n = static_cast<std::size_t>(std::max<std::int64_t>(n, 0));
    s.given = positions;
    return s;
}

std::string canonical_text(const CampaignConfig& config) { return canonical_json(config).dump(); }

std::string config_sha256(const CampaignConfig& config) {
    return sha256_hex(canonical_text(config));
}

StoreLayout make_layout(const CampaignConfig& config, const std::string& code_version) {
    StoreLayout layout;
    for (const auto& m : config.models) {
        layout.model_names.push_back(m.name);
        layout.friction.push_back(m.tangential.any() ? 1 : 0);
        layout.t_vis_ps.push_back(m.t_vis_ps);
    }
    layout.v_col_m_s = config.v_col_m_s.values();
    layout.b_off2 = config.b_off2.values();
    layout.n_realizations = config.realizations;
    layout.n_tar = config.n_tar();
    layout.n_pro = config.n_pro();
    layout.config_json = canonical_text(config);
    layout.config_sha256 = sha256_hex(layout.config_json);
    layout.code_version = code_version;
    return layout;
}

CollisionConfig collision_config(const CampaignConfig& config, const TaskIndex& index) {
    const TaskGrid grid = config.grid();
    const std::int64_t task = grid.flatten(index);  // throws for an index off the grid
    const ModelConfig& model = config.models[static_cast<std::size_t>(index.model)];
    CollisionConfig out;
    out.simulation.material = model.material;
    out.simulation.tangential = model.tangential;
    out.simulation.viscoelastic_time = model.t_vis_ps * seconds_per_ps;
    out.simulation.threads = config.threads_per_worker;
    out.v_col = config.v_col_m_s.values()[static_cast<std::size_t>(index.v)];
    out.b_off2 = config.b_off2.values()[static_cast<std::size_t>(index.b)];
    apply_engine_settings(config.engine, out);
    out.max_steps = config.max_steps;
    const auto& snap = config.snapshots.tasks;
    if (std::binary_search(snap.begin(), snap.end(), task)) {
        out.frame_interval = config.snapshots.every_us * seconds_per_us;
    }
    return out;
}

}  // namespace dem::campaign
