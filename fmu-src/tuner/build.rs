//! Links the system BLAS/LAPACK that Clarabel's PSD cones call (`?syevr`, `?potrf`, `?gemm`, ...).
//! Default: `-lopenblas` (Debian: `apt-get install -y libopenblas-dev`).
//! Override with e.g. `LMI_BLAS_LIBS=lapack,blas` for the reference libraries.
fn main() {
    println!("cargo:rerun-if-env-changed=LMI_BLAS_LIBS");
    let libs = std::env::var("LMI_BLAS_LIBS").unwrap_or_else(|_| "openblas".into());
    for lib in libs.split(',').filter(|s| !s.is_empty()) {
        println!("cargo:rustc-link-lib=dylib={lib}");
    }
}
