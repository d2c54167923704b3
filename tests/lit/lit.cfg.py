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

config.environment["PATH"] = os.pathsep.join(
    [config.fmp_bin_dir, config.filecheck_dir, config.environment.get("PATH", "/usr/bin:/bin")])
config.substitutions.append(("%samples", os.path.join(config.fmp_source_dir, "samples")))
config.substitutions.append(("%inputs", os.path.join(config.test_source_root, "Inputs")))
config.substitutions.append(("%python", config.python))
