# What the program is built from, in one place: included by the Makefile
# and by tests/fuzz/Makefile.fuzz.  Names are relative to src/.

# The C core; the SIMD kernels exist for x86-64, each compiled with its
# own ISA flags and chosen at run time.
QR_CORE_C	 = status.c limits.c quat.c rotation.c kernel.c kernel_scalar.c \
		   parse.c rotspec.c io.c detect.c format.c textrot.c obj.c \
		   ply.c
QR_KERNEL_ISA_C	 = kernel_sse2.c kernel_avx2.c kernel_avx512.c
ISA_FLAGS_kernel_sse2	= -msse2
ISA_FLAGS_kernel_avx2	= -mavx2
ISA_FLAGS_kernel_avx512	= -mavx512f -mavx512vl -mavx512dq
# The command-line program: the only code that prints or exits.
QR_CLI_C	 = cli/main.c cli/options.c cli/messages.c cli/print.c \
		   cli/stream_driver.c cli/gltf_driver.c cli/resources.c \
		   cli/materials.c cli/batch.c cli/frames.c
# Number text behind a C interface.
QR_CORE_CXX	 = numtext.cpp
# The glTF adapter, C++ behind extern "C" (include/quatrot/gltf*.h);
# tinygltf's implementation is compiled from Debian's header into our own
# translation unit (gltf_tinygltf.cpp), its namespace renamed: libdraco
# exports a clashing copy of the plain tinygltf symbols.
QR_GLTF_CXX	 = adapters/gltf_container.cpp adapters/gltf_json.cpp \
		   adapters/gltf_uri.cpp adapters/gltf_validate.cpp \
		   adapters/gltf_tinygltf.cpp adapters/gltf_load.cpp \
		   adapters/gltf_root.cpp adapters/json_splice.cpp \
		   adapters/gltf_edit.cpp adapters/gltf_output.cpp \
		   adapters/gltf_bake.cpp adapters/gltf_local.cpp \
		   adapters/gltf_rotate.cpp adapters/gltf_draco.cpp \
		   adapters/gltf_meshopt.cpp
# Libraries besides libc: Draco and meshoptimizer for the adapter.
QR_LIBS		 = -ldraco -lmeshoptimizer -lm -pthread
