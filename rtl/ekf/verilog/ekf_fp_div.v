// Iterative binary32 divider y = a / b for the association unit (1 / det of invert_symmetric3), the
// rounding rules of the engine's units (ekf_fp_mul.v): round to nearest even, subnormal inputs read
// as zero, a subnormal result flushed to zero of its sign after rounding (one rounding up to 2^-126
// stays normal), any NaN, 0 / 0 and inf / inf give 0x7FC00000. Restoring division, one quotient bit
// per clock: `start` latches a and b, `done` is high (with y) 26 clocks later, whatever the operands.
module ekf_fp_div (
    input  wire        clk,
    input  wire        rst,
    input  wire        start,
    input  wire [31:0] a,
    input  wire [31:0] b,
    output wire [31:0] y,
    output wire        done
);
    wire a_zero = a[30:23] == 8'd0;
    wire b_zero = b[30:23] == 8'd0;
    wire a_max  = a[30:23] == 8'hFF;
    wire b_max  = b[30:23] == 8'hFF;
    wire a_nan  = a_max && a[22:0] != 23'd0;
    wire b_nan  = b_max && b[22:0] != 23'd0;
    wire a_inf  = a_max && a[22:0] == 23'd0;
    wire b_inf  = b_max && b[22:0] == 23'd0;
    wire sign   = a[31] ^ b[31];
    wire [23:0] ma = {1'b1, a[22:0]};
    wire [23:0] mb = {1'b1, b[22:0]};
    wire shift_a = ma < mb;  // then x = 2 ma, so x / mb is in [1, 2)

    reg        special = 1'b0;
    reg [31:0] special_value = 32'd0;
    reg        q_sign = 1'b0;
    reg signed [10:0] q_exp = 11'sd0;  // biased exponent of the quotient's leading bit
    reg [23:0] divisor = 24'd0;
    reg [25:0] rem = 26'd0;
    reg [24:0] quot = 25'd0;
    reg [4:0]  count = 5'd0;
    reg        running = 1'b0;
    always @(posedge clk) begin
        if (rst) begin
            running <= 1'b0;
            count <= 5'd0;
        end else if (start) begin
            running <= 1'b1;
            count <= 5'd0;
            special <= a_nan || b_nan || a_inf || b_inf || a_zero || b_zero;
            if (a_nan || b_nan || (a_inf && b_inf) || (a_zero && b_zero)) special_value <= 32'h7FC00000;
            else if (a_inf || b_zero) special_value <= {sign, 8'hFF, 23'd0};
            else special_value <= {sign, 31'd0};
            q_sign <= sign;
            q_exp <= $signed({3'd0, a[30:23]}) - $signed({3'd0, b[30:23]}) + 11'sd127 - (shift_a ? 11'sd1 : 11'sd0);
            divisor <= mb;
            rem <= shift_a ? {1'b0, ma, 1'b0} : {2'b00, ma};
            quot <= 25'd0;
        end else if (running && count != 5'd25) begin
            if (rem >= {2'b00, divisor}) begin
                rem <= (rem - {2'b00, divisor}) << 1;
                quot <= {quot[23:0], 1'b1};
            end else begin
                rem <= rem << 1;
                quot <= {quot[23:0], 1'b0};
            end
            count <= count + 5'd1;
        end else if (running) begin
            running <= 1'b0;
        end
    end
    assign done = running && count == 5'd25;

    // quot: 24 significand bits and a guard bit; the remainder is the sticky bit.
    wire        sticky = rem != 26'd0;
    wire        normal = q_exp >= 11'sd1;
    /* verilator lint_off UNUSEDSIGNAL */  // bit 23: the hidden bit
    wire [24:0] rounded = {1'b0, quot[24:1]} + {24'd0, quot[0] && (sticky || quot[1])};
    /* verilator lint_on UNUSEDSIGNAL */
    wire signed [10:0] exp_after = q_exp + (rounded[24] ? 11'sd1 : 11'sd0);
    // Biased exponent 0: the subnormal quantum, 23 bits kept (quot[24:2]); only a round-up to 2^-126
    // survives, which needs those 23 bits all ones and the guard bit quot[1] set (the kept bit is odd).
    wire round_to_min_normal = &quot[24:1];
    assign y = special ? special_value :
               normal ? (exp_after >= 11'sd255 ? {q_sign, 8'hFF, 23'd0}
                                               : {q_sign, exp_after[7:0], rounded[22:0]}) :
               (q_exp == 11'sd0 && round_to_min_normal) ? {q_sign, 8'd1, 23'd0} : {q_sign, 31'd0};
endmodule
