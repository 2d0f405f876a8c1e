#include "sweep/slurm_scripts.hpp"

#include "io/atomic_file.hpp"

#include "io/shell_quote.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace chuteflow::sweep {

namespace fs = std::filesystem;

void write_slurm_scripts(const SweepPlan& plan, const std::string& out_dir,
                         const std::string& executable) {
    const std::string out = fs::absolute(out_dir).lexically_normal().string();
    const std::string exe = fs::absolute(executable).lexically_normal().string();
    const std::string name = fs::path(out).filename().string();
    const std::int64_t threads = plan.spec.threads_per_point;
    // A chain (with the refinement's points that hang on it) runs in one task, its points in
    // order, each after its predecessor; without a chain each group is one point.
    std::string groups;
    for (const auto& g : plan.groups()) {
        std::string points;
        for (std::size_t i : g) points += fmt::format(",{}", i);
        groups += ' ';
        groups += points.substr(1);
    }
    const std::size_t tasks = plan.groups().size();
    const std::string array = fmt::format(
        "#!/bin/bash\n"
        "# chuteflow sweep {name}: one array task per point or chain ({n} of them), written by\n"
        "# `chuteflow sweep --emit-slurm`. Add your site's #SBATCH lines (partition, account,\n"
        "# --time). A task cut by its time limit gets SIGTERM 120 s before, writes a\n"
        "# checkpoint and resumes when submitted again; finished points return at once.\n"
        "#SBATCH --job-name=chuteflow-{name}\n"
        "#SBATCH --array=0-{last}\n"
        "#SBATCH --ntasks=1\n"
        "#SBATCH --cpus-per-task={threads}\n"
        "#SBATCH --signal=TERM@120\n"
        "#SBATCH --output={log}/slurm-%A_%a.log\n"
        "export OMP_NUM_THREADS={threads}\n"
        "POINTS=({points})\n"
        "for point in ${{POINTS[$SLURM_ARRAY_TASK_ID]//,/ }}; do\n"
        "  {exe} sweep {sweep} --out {out} --point \"$point\" || exit $?\n"
        "done\n",
        fmt::arg("name", name), fmt::arg("n", tasks), fmt::arg("last", tasks - 1),
        fmt::arg("points", groups.substr(1)), fmt::arg("threads", threads), fmt::arg("log", out),
        fmt::arg("exe", io::shell_quoted(exe)),
        fmt::arg("sweep", io::shell_quoted((fs::path(out) / kSweepFile).string())),
        fmt::arg("out", io::shell_quoted(out)));
    const std::string aggregate =
        fmt::format("#!/bin/bash\n"
                    "# chuteflow sweep {name}: phase_diagram.csv and scaling.json once the array "
                    "has run.\n"
                    "#SBATCH --job-name=chuteflow-{name}-tables\n"
                    "#SBATCH --ntasks=1\n"
                    "#SBATCH --cpus-per-task=1\n"
                    "#SBATCH --output={log}/slurm-aggregate-%j.log\n"
                    "exec {exe} analyze {out}\n",
                    fmt::arg("name", name), fmt::arg("log", out),
                    fmt::arg("exe", io::shell_quoted(exe)), fmt::arg("out", io::shell_quoted(out)));
    const std::string submit = "#!/bin/bash\n"
                               "# Submits the point array, then the tables after it.\n"
                               "set -euo pipefail\n"
                               "cd \"$(dirname \"$0\")\"\n"
                               "jid=$(sbatch --parsable sweep.slurm)\n"
                               "sbatch --dependency=afterany:\"${jid%%;*}\" aggregate.slurm\n"
                               "echo \"submitted array $jid\"\n";
    io::write_file_atomically((fs::path(out) / "sweep.slurm").string(), array);
    io::write_file_atomically((fs::path(out) / "aggregate.slurm").string(), aggregate);
    io::write_file_atomically((fs::path(out) / "submit.sh").string(), submit);
    fs::permissions(fs::path(out) / "submit.sh", fs::perms::owner_exec | fs::perms::group_exec,
                    fs::perm_options::add);
}

} // namespace chuteflow::sweep
