#pragma once
// Runs the dustdem executable (DUSTDEM_EXE, set by tests/cli/CMakeLists.txt) in a fresh
// temporary folder and captures its exit code, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dem::cli_test {

namespace fs = std::filesystem;

struct CommandResult {
    int exit_code = -1;
    std::string out;  ///< stdout
    std::string err;  ///< stderr
};

inline std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

inline void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

/// Runs `command` (a shell command line) in `folder`; stdout and stderr go to files outside
/// it so that the folder holds only what the command wrote.
inline CommandResult run_shell(const std::string& command, const fs::path& folder) {
    const fs::path capture = folder.parent_path() / (folder.filename().string() + ".capture");
    fs::create_directories(capture);
    const std::string line = "cd '" + folder.string() + "' && " + command + " > '" +
                             (capture / "out").string() + "' 2> '" + (capture / "err").string() +
                             "' < /dev/null";
    const int status = std::system(line.c_str());
    CommandResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_text(capture / "out");
    result.err = read_text(capture / "err");
    fs::remove_all(capture);
    return result;
}

/// A test fixture with its own empty folder, removed afterwards.
class CliTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        folder_ = fs::temp_directory_path() /
                  ("dustdem-cli-" + std::string(info->test_suite_name()) + "-" + info->name() +
                   "-" + std::to_string(getpid()));
        fs::remove_all(folder_);
        fs::create_directories(folder_);
    }
    void TearDown() override { fs::remove_all(folder_); }

    /// `dustdem <args>` in the test's folder.
    CommandResult dustdem(const std::string& args) const {
        return run_shell(std::string("'") + DUSTDEM_EXE + "' " + args, folder_);
    }

    /// Names of the files in the test's folder, sorted.
    std::vector<std::string> files() const {
        std::vector<std::string> names;
        for (const auto& entry : fs::directory_iterator(folder_)) {
            names.push_back(entry.path().filename().string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    const fs::path& folder() const { return folder_; }

private:
    fs::path folder_;
};

/// Whether /usr/bin/python3 can import h5py.
inline bool have_h5py() {
    const std::string command =
        std::string(DUSTDEM_PYTHON) + " -c 'import h5py' > /dev/null 2>&1";
    return std::system(command.c_str()) == 0;
}

}  // namespace dem::cli_test
