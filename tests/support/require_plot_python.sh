# Sourced by the test drivers that run the figure scripts of analysis/ with /usr/bin/python3.
#
# require_plot_python: exits 77 (CTest's SKIP_RETURN_CODE of those tests) with the reason
# unless /usr/bin/python3 exists and has numpy, matplotlib and h5py.
require_plot_python() {
    if [ ! -x /usr/bin/python3 ]; then
        echo "SKIPPED: /usr/bin/python3 does not exist; the figures need it (with numpy, matplotlib, h5py)"
        exit 77
    fi
    if ! missing=$(/usr/bin/python3 -c '
import importlib.util, sys
missing = [m for m in ("numpy", "matplotlib", "h5py") if importlib.util.find_spec(m) is None]
print(" ".join(missing))
sys.exit(1 if missing else 0)'); then
        echo "SKIPPED: /usr/bin/python3 has no module(s) $missing (Debian: apt-get install python3-matplotlib python3-h5py)"
        exit 77
    fi
}
