// Test top: the engine's multiplier and adder side by side, for checking them against the C++
// model pair by pair (tests/ekf_engine/test_ekf_rtl.cpp). Not part of the engine.
module ekf_fp_units (
    input  wire        clk,
    input  wire [31:0] a,
    input  wire [31:0] b,
    output wire [31:0] product,
    output wire [31:0] sum
);
    ekf_fp_mul mul (.clk(clk), .en(1'b1), .a(a), .b(b), .y(product));
    ekf_fp_add add (.clk(clk), .en(1'b1), .a(a), .b(b), .y(sum));
endmodule
