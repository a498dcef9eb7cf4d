"""The compiled parts of pmwatch: the bulk reader's byte scanner (``pmwatch/parse/_scan.c``) and
the features of many PMIs in one pass (``pmwatch/index/_features.c``).

Optional: without a C compiler the install goes on, and pmwatch reads with numpy and Arrow
instead (the same results, more slowly; see docs/performance.md)."""

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

FEATURES = "pmwatch.index._features"


class BuildExt(build_ext):
    """GCC and Clang may fuse a product and a sum into one rounding: the features must add each
    rounded square as numpy does."""

    def build_extensions(self) -> None:
        if self.compiler.compiler_type == "unix":
            for ext in self.extensions:
                if ext.name == FEATURES:
                    ext.extra_compile_args.append("-ffp-contract=off")
        super().build_extensions()


setup(
    ext_modules=[
        Extension("pmwatch.parse._scan", ["pmwatch/parse/_scan.c"], optional=True),
        Extension(FEATURES, ["pmwatch/index/_features.c"], optional=True),
    ],
    cmdclass={"build_ext": BuildExt},
)
