#include "campaign/reduce_report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>

namespace dem::campaign {

namespace {

constexpr std::string_view dash = "—";  // a NaN in the printed table

/// The definitions, for the JSON (one line each) and the table footer (wrapped).
constexpr std::string_view definition_f_gro =
    "<f_gro>: trapezoid rule in B_off^2 over a (model, v_col) column, mean over realizations; "
    "f_gro_stderr: standard error of that mean (0 with one realization)";
constexpr std::string_view definition_v_fra =
    "v_fra: where the realization-mean <f_gro>(v_col) first changes sign from + to - (linear "
    "in log10 v_col); v_fra_stderr: standard error of the v_fra of the realizations that "
    "cross (0 with one realization, NaN if fewer than two of several cross)";
constexpr std::string_view definition_missing =
    "a (model, v_col) column with a task not done is NaN in every table";
/// The table footer with several realizations (the ± and "crossing in" rows) ...
constexpr std::string_view footer_realizations =
    "<f_gro>: trapezoid rule in B_off^2, mean over realizations; ± its standard error.\n"
    "v_fra:   where the realization-mean <f_gro>(v_col) first changes sign from + to -\n"
    "         (linear in log10 v_col); ± the standard error of the v_fra of the realizations\n"
    "         that cross on their own (\"crossing in\"; NaN if fewer than two do).\n";
/// ... and with one.
constexpr std::string_view footer_one_realization =
    "<f_gro>: trapezoid rule in B_off^2 (one realization).\n"
    "v_fra:   where <f_gro>(v_col) first changes sign from + to - (linear in log10 v_col).\n";
constexpr std::string_view footer_dash =
    "—:       no value: a (model, v_col) column with a task not done (NaN in /reduced), or,\n"
    "         for v_fra, no + to - change or a missing column before it.\n"
    "energy_error_rel: |E(t_end) + E_dis - E(0)| / E_kin0 of the model's done tasks (the\n"
    "         energy ledger's closure; nan: no task done).\n";

std::string printf_text(const char* format, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}

/// Shortest text that reads back to the same double; "nan", "inf", "-inf" otherwise.
std::string number_text(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string csv_field(std::string_view text) {
    if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

/// Columns on a terminal: UTF-8 code points (every byte but continuation bytes 10xxxxxx).
std::size_t display_width(std::string_view text) {
    std::size_t width = 0;
    for (const char c : text) {
        if ((static_cast<unsigned char>(c) & 0xC0U) != 0x80U) ++width;
    }
    return width;
}

std::string pad_left(std::string_view text, std::size_t width) {
    const std::size_t w = display_width(text);
    return std::string(w < width ? width - w : 0, ' ') + std::string(text);
}

std::string status_counts_text(const Reduction& r) {
    std::string out;
    for (std::size_t s = 0; s < r.status_counts.size(); ++s) {
        if (s == static_cast<std::size_t>(TaskStatus::Done) || r.status_counts[s] == 0) continue;
        if (!out.empty()) out += ", ";
        out += std::to_string(r.status_counts[s]) + " " +
               std::string(to_string(static_cast<TaskStatus>(s)));
    }
    return out;
}

/// Row-major [n_models][n_v] nested JSON array of a flat table.
nlohmann::json nested(const std::vector<double>& flat, std::size_t n_models, std::size_t n_v) {
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t m = 0; m < n_models; ++m) {
        nlohmann::json row = nlohmann::json::array();
        for (std::size_t v = 0; v < n_v; ++v) row.push_back(flat[m * n_v + v]);
        out.push_back(std::move(row));
    }
    return out;
}

std::int64_t crossings(const std::vector<double>& per_realization) {
    std::int64_t k = 0;
    for (const double v : per_realization) k += std::isnan(v) ? 0 : 1;
    return k;
}

/// "v_fra 41.0 ± 1.2 m/s" of model m; no "±" with one realization (no error estimate).
std::string v_fra_text(const Reduction& r, std::size_t m) {
    std::string out = "v_fra " + printf_text("%.4g", r.tables.v_fra_m_s[m]);
    if (r.n_realizations >= 2) out += " ± " + printf_text("%.2g", r.tables.v_fra_stderr_m_s[m]);
    return out + " m/s";
}

/// "v_fra against r1": each radius family's v_fra and the fitted exponent, or "" if none.
std::string radius_report(const Reduction& r) {
    if (r.radius_families.empty()) return "";
    std::string out = "\nv_fra against the monomer radius r1 (models that differ in r1 only):\n";
    for (const RadiusFamily& family : r.radius_families) {
        for (std::size_t i = 0; i < family.models.size(); ++i) {
            const std::size_t m = family.models[i];
            out += "  " + r.model_names[m] + ": r1 " +
                   printf_text("%.3g", family.radius_m[i] * 1e6) + " um, " + v_fra_text(r, m) +
                   "\n";
        }
        out += "    v_fra ∝ r1^x: ";
        if (!family.fit) {
            out += "no fit (fewer than two of these models have a v_fra)\n";
            continue;
        }
        const analysis::PowerLawFit& f = *family.fit;
        out += "x = " + printf_text("%.3f", f.exponent) + " ± " +
               (std::isfinite(f.exponent_stderr) ? printf_text("%.3f", f.exponent_stderr)
                                                 : std::string("— (two points fit any line)")) +
               " over " + std::to_string(f.points) + " radii" +
               (f.weighted ? " (weighted by the v_fra errors)"
                           : " (unweighted: some v_fra has no error; error from the scatter)") +
               "\n";
    }
    return out;
}

/// A model's two sides (MassRatioFamily::sides, JSON) for people: "target t.xyz, projectile
/// bpca 10" (a file by its name, whose size is in the file).
std::string sides_text(const std::string& sides) {
    nlohmann::json pair;
    try {
        pair = nlohmann::json::parse(sides);
    } catch (const nlohmann::json::exception&) {
        return sides;
    }
    std::string out;
    for (const char* side : {"target", "projectile"}) {
        const nlohmann::json s = pair.value(side, nlohmann::json::object());
        std::string text = "?";
        if (s.contains("file") && s["file"].is_string()) {
            text = std::filesystem::path(s["file"].get<std::string>()).filename().string();
        } else if (s.contains("kind") && s["kind"].is_string() && s.contains("n")) {
            text = s["kind"].get<std::string>() + " " + s["n"].dump();
        }
        out += (out.empty() ? "" : ", ") + std::string(side) + " " + text;
    }
    return out;
}

/// "v_fra against N_pro/N_tar": each mass-ratio family's v_fra, or "" if none.
std::string mass_ratio_report(const Reduction& r) {
    if (r.mass_ratio_families.empty()) return "";
    std::string out =
        "\nv_fra against the mass ratio N_pro/N_tar (models that differ in their aggregates "
        "only):\n";
    for (const MassRatioFamily& family : r.mass_ratio_families) {
        for (std::size_t i = 0; i < family.models.size(); ++i) {
            const std::size_t m = family.models[i];
            std::string sides;
            if (family.n_tar[i] > 0 && family.n_pro[i] > 0) {
                const double q = static_cast<double>(family.n_pro[i]) /
                                 static_cast<double>(family.n_tar[i]);
                sides = "N_tar " + std::to_string(family.n_tar[i]) + ", N_pro " +
                        std::to_string(family.n_pro[i]) + ", N_pro/N_tar " +
                        printf_text("%.3g", q);
            } else {
                sides = sides_text(family.sides[i]);  // a side from a file: no size in /config
            }
            out += "  " + r.model_names[m] + ": " + sides + ", " + v_fra_text(r, m) + "\n";
        }
    }
    return out;
}

}  // namespace

std::string format_table(const Reduction& r, std::string_view title) {
    const std::size_t n_models = r.n_models();
    const std::size_t n_v = r.n_v();
    const bool with_error = r.n_realizations > 1;
    const auto value_cell = [&](double value, double error, const char* format,
                                const char* error_format) {
        if (std::isnan(value)) return std::string(dash);
        std::string cell = printf_text(format, value);
        if (with_error) {
            cell += " ± ";
            cell += std::isnan(error) ? std::string(dash) : printf_text(error_format, error);
        }
        return cell;
    };

    // cells[row][column]; column 0 is the row label.
    std::vector<std::vector<std::string>> cells;
    std::vector<std::string> header{"v_col [m s^-1]"};
    for (const auto& name : r.model_names) header.push_back(name);
    cells.push_back(std::move(header));
    for (std::size_t v = 0; v < n_v; ++v) {
        std::vector<std::string> row{printf_text("%.4g", r.v_col_m_s[v])};
        for (std::size_t m = 0; m < n_models; ++m) {
            row.push_back(value_cell(r.tables.f_gro_mean[m * n_v + v],
                                     r.tables.f_gro_stderr[m * n_v + v], "%+.3f", "%.3f"));
        }
        cells.push_back(std::move(row));
    }
    const std::size_t first_footer_row = cells.size();
    std::vector<std::string> v_fra{"v_fra [m s^-1]"};
    for (std::size_t m = 0; m < n_models; ++m) {
        v_fra.push_back(
            value_cell(r.tables.v_fra_m_s[m], r.tables.v_fra_stderr_m_s[m], "%.4g", "%.2g"));
    }
    cells.push_back(std::move(v_fra));
    if (with_error) {
        std::vector<std::string> crossing{"crossing in"};
        for (std::size_t m = 0; m < n_models; ++m) {
            crossing.push_back(std::to_string(crossings(r.v_fra_per_realization_m_s[m])) + "/" +
                               std::to_string(r.n_realizations) + " real.");
        }
        cells.push_back(std::move(crossing));
    }
    std::vector<std::string> error_max{"max energy_error_rel"};
    std::vector<std::string> error_median{"median energy_error_rel"};
    for (std::size_t m = 0; m < n_models; ++m) {
        error_max.push_back(printf_text("%.2e", r.energy_error_by_model[m].max));
        error_median.push_back(printf_text("%.2e", r.energy_error_by_model[m].median));
    }
    cells.push_back(std::move(error_max));
    cells.push_back(std::move(error_median));

    std::vector<std::size_t> width(n_models + 1, 0);
    for (const auto& row : cells) {
        for (std::size_t c = 0; c < row.size(); ++c) {
            width[c] = std::max(width[c], display_width(row[c]));
        }
    }
    std::size_t total = 0;
    for (const std::size_t w : width) total += w + 2;

    std::string out;
    out += std::string(title) + "\n";
    out += "<f_gro> (dimensionless): " + std::to_string(n_models) + " models x " +
           std::to_string(n_v) + " v_col x " + std::to_string(r.b_off2.size()) + " B_off^2 x " +
           std::to_string(r.n_realizations) + " realization(s); " +
           std::to_string(r.status_counts[static_cast<std::size_t>(TaskStatus::Done)]) + " of " +
           std::to_string(r.n_tasks()) + " tasks done\n\n";
    const std::string rule(total, '-');
    for (std::size_t row = 0; row < cells.size(); ++row) {
        if (row == 1 || row == first_footer_row) out += rule + "\n";
        std::string line;
        for (std::size_t c = 0; c < cells[row].size(); ++c) {
            line.append("  ").append(pad_left(cells[row][c], width[c]));
        }
        out += line + "\n";
    }
    out.append("\n").append(with_error ? footer_realizations : footer_one_realization);
    out.append(footer_dash);
    out.append(radius_report(r));
    out.append(mass_ratio_report(r));
    return out;
}

std::string missing_report(const Reduction& r, std::size_t max_ranges) {
    if (r.missing_tasks.empty()) return {};
    std::string out = std::to_string(r.missing_tasks.size()) + " of " +
                      std::to_string(r.n_tasks()) + " tasks are not done (" +
                      status_counts_text(r) + "); they are left out\n";

    std::vector<std::pair<std::int64_t, std::int64_t>> ranges;
    for (const std::int64_t t : r.missing_tasks) {
        if (!ranges.empty() && ranges.back().second + 1 == t) {
            ranges.back().second = t;
        } else {
            ranges.emplace_back(t, t);
        }
    }
    out += "  missing tasks:";
    for (std::size_t i = 0; i < ranges.size() && i < max_ranges; ++i) {
        out.append(i == 0 ? " " : ", ").append(std::to_string(ranges[i].first));
        if (ranges[i].second != ranges[i].first) {
            out.append("-").append(std::to_string(ranges[i].second));
        }
    }
    if (ranges.size() > max_ranges) {
        out += ", … (" + std::to_string(ranges.size() - max_ranges) + " more ranges)";
    }
    out += "\n";

    const std::size_t n_v = r.n_v();
    const std::size_t n_b = r.b_off2.size();
    std::vector<std::int64_t> per_column(r.n_models() * n_v, 0);
    for (const std::int64_t t : r.missing_tasks) {
        const auto column = static_cast<std::size_t>(t) / n_b % (r.n_models() * n_v);
        ++per_column[column];
    }
    const std::int64_t tasks_per_column =
        static_cast<std::int64_t>(r.n_realizations) * static_cast<std::int64_t>(n_b);
    for (std::size_t m = 0; m < r.n_models(); ++m) {
        std::string holes;
        for (std::size_t v = 0; v < n_v; ++v) {
            const std::int64_t missing = per_column[m * n_v + v];
            if (missing == 0) continue;
            if (!holes.empty()) holes += "; ";
            holes += printf_text("%.4g", r.v_col_m_s[v]) + " m/s (" + std::to_string(missing) +
                     "/" + std::to_string(tasks_per_column) + " missing)";
        }
        if (!holes.empty()) out += "  " + r.model_names[m] + ": NaN at v_col = " + holes + "\n";
    }
    return out;
}

std::string f_gro_csv(const Reduction& r) {
    std::string out =
        "model,v_col [m s^-1],f_gro_mean [1],f_gro_stderr [1],f_gro_plain_mean [1],complete [1]\n";
    const std::size_t n_v = r.n_v();
    for (std::size_t m = 0; m < r.n_models(); ++m) {
        for (std::size_t v = 0; v < n_v; ++v) {
            const std::size_t i = m * n_v + v;
            out += csv_field(r.model_names[m]) + "," + number_text(r.v_col_m_s[v]) + "," +
                   number_text(r.tables.f_gro_mean[i]) + "," +
                   number_text(r.tables.f_gro_stderr[i]) + "," +
                   number_text(r.tables.f_gro_plain_mean[i]) + "," + std::to_string(r.complete[i]) +
                   "\n";
        }
    }
    return out;
}

std::string v_fra_csv(const Reduction& r) {
    std::string out =
        "model,v_fra [m s^-1],v_fra_stderr [m s^-1],realizations_crossing [1],realizations [1]\n";
    for (std::size_t m = 0; m < r.n_models(); ++m) {
        out += csv_field(r.model_names[m]) + "," + number_text(r.tables.v_fra_m_s[m]) + "," +
               number_text(r.tables.v_fra_stderr_m_s[m]) + "," +
               std::to_string(crossings(r.v_fra_per_realization_m_s[m])) + "," +
               std::to_string(r.n_realizations) + "\n";
    }
    return out;
}

std::string n_cum_csv(const Reduction& r) {
    std::string out = "model,v_col [m s^-1],N [1],n_cum_mean [1]\n";
    const std::size_t n_v = r.n_v();
    const std::size_t n_sizes = r.tables.n_cum_sizes.size();
    for (std::size_t m = 0; m < r.n_models(); ++m) {
        for (std::size_t v = 0; v < n_v; ++v) {
            const std::string prefix =
                csv_field(r.model_names[m]) + "," + number_text(r.v_col_m_s[v]) + ",";
            for (std::size_t s = 0; s < n_sizes; ++s) {
                out += prefix + std::to_string(r.tables.n_cum_sizes[s]) + "," +
                       number_text(r.tables.n_cum_mean[(m * n_v + v) * n_sizes + s]) + "\n";
            }
        }
    }
    return out;
}

std::string energies_csv(const Reduction& r) {
    std::string out = "model,v_col [m s^-1]";
    for (const auto& table : r.tables.tables) {
        out.append(",").append(table.name).append(" [").append(table.unit).append("]");
    }
    out += "\n";
    const std::size_t n_v = r.n_v();
    for (std::size_t m = 0; m < r.n_models(); ++m) {
        for (std::size_t v = 0; v < n_v; ++v) {
            out += csv_field(r.model_names[m]) + "," + number_text(r.v_col_m_s[v]);
            for (const auto& table : r.tables.tables) {
                out.append(",").append(number_text(table.values[m * n_v + v]));
            }
            out += "\n";
        }
    }
    return out;
}

nlohmann::json to_json(const Reduction& r) {
    const std::size_t n_models = r.n_models();
    const std::size_t n_v = r.n_v();
    const std::size_t n_sizes = r.tables.n_cum_sizes.size();
    nlohmann::json j;
    j["models"] = r.model_names;
    j["v_col_m_s"] = r.v_col_m_s;
    j["b_off2"] = r.b_off2;
    j["n_realizations"] = r.n_realizations;
    j["n_tot"] = r.n_tot;
    j["tasks"] = {{"total", r.n_tasks()},          {"pending", r.status_counts[0]},
                  {"running", r.status_counts[1]}, {"done", r.status_counts[2]},
                  {"failed", r.status_counts[3]},  {"missing", r.missing_tasks}};
    nlohmann::json complete = nlohmann::json::array();
    for (std::size_t m = 0; m < n_models; ++m) {
        nlohmann::json row = nlohmann::json::array();
        for (std::size_t v = 0; v < n_v; ++v) row.push_back(r.complete[m * n_v + v] != 0);
        complete.push_back(std::move(row));
    }
    j["complete"] = std::move(complete);
    j["f_gro_mean"] = nested(r.tables.f_gro_mean, n_models, n_v);
    j["f_gro_stderr"] = nested(r.tables.f_gro_stderr, n_models, n_v);
    j["f_gro_plain_mean"] = nested(r.tables.f_gro_plain_mean, n_models, n_v);
    j["v_fra_m_s"] = r.tables.v_fra_m_s;
    j["v_fra_stderr_m_s"] = r.tables.v_fra_stderr_m_s;
    j["v_fra_per_realization_m_s"] = r.v_fra_per_realization_m_s;
    nlohmann::json energy_error = nlohmann::json::array();
    for (const auto& e : r.energy_error_by_model) {
        energy_error.push_back({{"max", e.max}, {"median", e.median}, {"done_tasks", e.n}});
    }
    j["energy_error_rel"] = std::move(energy_error);  // [n_models], over the done tasks
    j["n_cum_sizes"] = r.tables.n_cum_sizes;
    nlohmann::json n_cum = nlohmann::json::array();
    for (std::size_t m = 0; m < n_models; ++m) {
        nlohmann::json model = nlohmann::json::array();
        for (std::size_t v = 0; v < n_v; ++v) {
            const auto first =
                r.tables.n_cum_mean.begin() + static_cast<std::ptrdiff_t>((m * n_v + v) * n_sizes);
            model.push_back(
                std::vector<double>(first, first + static_cast<std::ptrdiff_t>(n_sizes)));
        }
        n_cum.push_back(std::move(model));
    }
    j["n_cum_mean"] = std::move(n_cum);
    nlohmann::json tables = nlohmann::json::object();
    for (const auto& table : r.tables.tables) {
        tables[table.name] = {{"unit", table.unit},
                              {"values", nested(table.values, n_models, n_v)}};
    }
    j["tables"] = std::move(tables);
    nlohmann::json families = nlohmann::json::array();
    for (const RadiusFamily& family : r.radius_families) {
        nlohmann::json names = nlohmann::json::array();
        for (const std::size_t m : family.models) names.push_back(r.model_names[m]);
        nlohmann::json item = {{"models", names}, {"radius_m", family.radius_m}};
        if (family.fit) {
            item["exponent"] = family.fit->exponent;
            item["exponent_stderr"] = family.fit->exponent_stderr;  // NaN (null): no estimate
            item["points"] = family.fit->points;
            item["weighted"] = family.fit->weighted;
        }
        families.push_back(std::move(item));
    }
    j["v_fra_vs_radius"] = std::move(families);  // v_fra ∝ r1^exponent per radius family
    nlohmann::json ratios = nlohmann::json::array();
    for (const MassRatioFamily& family : r.mass_ratio_families) {
        nlohmann::json names = nlohmann::json::array();
        for (const std::size_t m : family.models) names.push_back(r.model_names[m]);
        // n_tar, n_pro: -1 for a side read from a file (its size is in the file)
        ratios.push_back({{"models", names}, {"n_tar", family.n_tar}, {"n_pro", family.n_pro}});
    }
    j["v_fra_vs_mass_ratio"] = std::move(ratios);  // v_fra per model: tables.v_fra_m_s
    j["definitions"] = {{"f_gro_mean", definition_f_gro},
                        {"v_fra_m_s", definition_v_fra},
                        {"missing", std::string(definition_missing) + "; NaN is null here"}};
    return j;
}

}  // namespace dem::campaign
