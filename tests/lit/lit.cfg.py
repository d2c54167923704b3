# lit configuration of fmp's golden tests: one file per behaviour, RUN lines run the just-built
# tools, CHECK lines say what they must print. See tests/README.md.
import os
import lit.formats

config.name = "fmp"
config.test_format = lit.formats.ShTest(execute_external=True)
config.suffixes = [".test"]
config.excludes = ["Inputs"]
config.test_source_root = os.path.dirname(__file__)
config.test_exec_root = os.path.join(os.path.dirname(config.fmp_bin_dir), "tests", "lit-out")

# CMake may find FileCheck as /usr/bin/FileCheck-14, a link into LLVM's own bin directory; that
# directory, not /usr/bin, holds FileCheck, count, not and split-file under their plain names.
llvm_tools_dir = config.filecheck_dir
for name in ("FileCheck", "FileCheck-14"):
    candidate = os.path.join(config.filecheck_dir, name)
    if os.path.exists(candidate):
        llvm_tools_dir = os.path.dirname(os.path.realpath(candidate))
        break
for tool in ("FileCheck", "count", "not", "split-file"):
    if not os.path.exists(os.path.join(llvm_tools_dir, tool)):
        lit_config.fatal("%s not found in %s (Debian package llvm-14-tools)" % (tool, llvm_tools_dir))

config.environment["PATH"] = os.pathsep.join(
    [config.fmp_bin_dir, llvm_tools_dir, config.environment.get("PATH", "/usr/bin:/bin")])
config.substitutions.append(("%samples", os.path.join(config.fmp_source_dir, "samples")))
# %tasks: tests/tasks, the variants of the samples kept for tests (e.g. the per-vertex readings).
config.substitutions.append(("%tasks", os.path.join(config.fmp_source_dir, "tests", "tasks")))
config.substitutions.append(("%inputs", os.path.join(config.test_source_root, "Inputs")))
config.substitutions.append(("%python", config.python))
# %scripts: the project's scripts (independent checks that share no code with the tools).
config.substitutions.append(("%scripts", os.path.join(config.fmp_source_dir, "scripts")))
# %guarantee: the guarantee test's scripts (tests/guarantee); %bin: the tools' directory, for the
# scripts that take it (--bin).
config.substitutions.append(("%guarantee", os.path.join(config.fmp_source_dir, "tests", "guarantee")))
config.substitutions.append(("%bin", config.fmp_bin_dir))

# %expect-exit CODE CMD...: runs CMD and fails unless it exits with exactly CODE (a test tells an
# invalid input, exit 2, from an i/o error, exit 3, and from a crash).
config.substitutions.append(
    ("%expect-exit", "sh " + os.path.join(config.test_source_root, "expect-exit.sh")))
# %FileCheck-whole: FileCheck whose CHECK lines must match whole lines and account for every
# non-empty line of the input (a diagnostic test then also says that nothing else was printed).
config.substitutions.append(
    ("%FileCheck-whole", "FileCheck --match-full-lines '--implicit-check-not={{.}}'"))
