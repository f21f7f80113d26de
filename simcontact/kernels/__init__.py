"""Pure numerical kernels (numba, arrays and scalars only).

LLVM vectorises a loop whose arrays it cannot prove disjoint only behind runtime overlap checks,
and by default gives up above 128 of them. The first-order march's one-pass row
(:func:`.godunov._one_pass_row`) reads and writes 6 fields of 3 rows and 3 scratch rows in one
loop and needs ~400: the limit is raised here, before any kernel is compiled (the option is
LLVM's, for the whole process; it only lets more loops vectorise, which changes no result: the
kernels vectorise no reductions without ``fastmath``).
"""

import llvmlite.binding as _llvm

_llvm.set_option("simcontact", "-vectorize-memory-check-threshold=1024")
