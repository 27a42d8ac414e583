// Compiles abi_test.cpp (a C++ client of mcdem.h) into a static library for the tests.
fn main() {
    println!("cargo:rerun-if-changed=abi_test.cpp");
    println!("cargo:rerun-if-changed=mcdem.h");
    cc::Build::new()
        .cpp(true)
        .std("c++11")
        .warnings(true)
        .extra_warnings(true)
        .flag_if_supported("-Werror")
        .include(".")
        .file("abi_test.cpp")
        .compile("mcdem_abi_cpp");
}
