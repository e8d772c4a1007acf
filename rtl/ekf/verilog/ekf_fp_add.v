// Pipelined binary32 adder, 4 stages (y is valid 4 enabled clocks after a, b), the rules of
// rtl/ekf/engine/ekf_engine.h (see ekf_fp_mul.v). Guard, round and sticky bits below the 24-bit
// significand: with an exponent difference of 2 or more at most one left shift follows, so the
// sticky bit never reaches the guard position; with 0 or 1 no bit is lost.
module ekf_fp_add (
    input  wire        clk,
    input  wire        en,
    input  wire [31:0] a,
    input  wire [31:0] b,
    output wire [31:0] y
);
    // ---- stage 1: classify, order by magnitude ----
    wire a_zero = a[30:23] == 8'd0;
    wire b_zero = b[30:23] == 8'd0;
    wire a_max  = a[30:23] == 8'hFF;
    wire b_max  = b[30:23] == 8'hFF;
    wire a_nan  = a_max && a[22:0] != 23'd0;
    wire b_nan  = b_max && b[22:0] != 23'd0;
    wire a_inf  = a_max && a[22:0] == 23'd0;
    wire b_inf  = b_max && b[22:0] == 23'd0;
    wire a_big  = a[30:0] >= b[30:0];
    wire [31:0] greater = a_big ? a : b;
    wire [30:0] lesser = a_big ? b[30:0] : a[30:0];  // its sign only matters via s1_subtract

    reg        s1_special = 1'b0;
    reg [31:0] s1_special_value = 32'd0;
    reg        s1_sign_big = 1'b0;
    reg        s1_subtract = 1'b0;
    reg [7:0]  s1_exp = 8'd0;
    reg [7:0]  s1_diff = 8'd0;
    reg [23:0] s1_m_big = 24'd0;
    reg [23:0] s1_m_small = 24'd0;
    always @(posedge clk) if (en) begin
        s1_special <= a_nan || b_nan || a_inf || b_inf || a_zero || b_zero;
        if (a_nan || b_nan || (a_inf && b_inf && a[31] != b[31])) s1_special_value <= 32'h7FC00000;
        else if (a_inf)            s1_special_value <= a;
        else if (b_inf)            s1_special_value <= b;
        else if (a_zero && b_zero) s1_special_value <= {a[31] & b[31], 31'd0};
        else if (a_zero)           s1_special_value <= b;
        else                       s1_special_value <= a;
        s1_sign_big <= greater[31];
        s1_subtract <= a[31] != b[31];
        s1_exp      <= greater[30:23];
        s1_diff     <= greater[30:23] - lesser[30:23];
        s1_m_big    <= {1'b1, greater[22:0]};
        s1_m_small  <= {1'b1, lesser[22:0]};
    end

    // ---- stage 2: align the smaller, add or subtract ----
    wire [26:0] small_ext = {s1_m_small, 3'b000};
    wire [26:0] shifted   = small_ext >> s1_diff;
    wire        lost      = (shifted << s1_diff) != small_ext;
    wire [26:0] aligned   = s1_diff >= 8'd27 ? 27'd1 : (shifted | {26'd0, lost});
    wire [27:0] big_ext   = {1'b0, s1_m_big, 3'b000};
    wire [27:0] sum       = s1_subtract ? big_ext - {1'b0, aligned} : big_ext + {1'b0, aligned};

    reg        s2_special = 1'b0;
    reg [31:0] s2_special_value = 32'd0;
    reg        s2_sign = 1'b0;
    reg [7:0]  s2_exp = 8'd0;
    reg [27:0] s2_sum = 28'd0;
    always @(posedge clk) if (en) begin
        // Exact cancellation gives +0.
        s2_special       <= s1_special || sum == 28'd0;
        s2_special_value <= s1_special ? s1_special_value : 32'd0;
        s2_sign          <= s1_sign_big;
        s2_exp           <= s1_exp;
        s2_sum           <= sum;
    end

    // ---- stage 3: normalise (leading one to bit 27) ----
    reg [4:0] top;
    integer k;
    always @* begin
        top = 5'd0;
        for (k = 0; k < 28; k = k + 1)
            if (s2_sum[k]) top = k[4:0];
    end
    wire [27:0] normalised = s2_sum << (5'd27 - top);
    // Biased exponent of the leading bit: e + top - 26.
    wire signed [10:0] biased = $signed({3'b000, s2_exp}) + $signed({6'd0, top}) - 11'sd26;

    reg        s3_special = 1'b0;
    reg [31:0] s3_special_value = 32'd0;
    reg        s3_sign = 1'b0;
    reg        s3_flush = 1'b0;
    reg [7:0]  s3_exp = 8'd0;
    reg [27:0] s3_norm = 28'd0;
    always @(posedge clk) if (en) begin
        s3_special       <= s2_special;
        s3_special_value <= s2_special_value;
        s3_sign          <= s2_sign;
        // An inexact sum has a leading bit at 2^-124 or above, so below 2^-126 it is exact: flushed.
        s3_flush         <= biased <= 11'sd0;
        s3_exp           <= biased[7:0];
        s3_norm          <= normalised;
    end

    // ---- stage 4: round, pack ----
    wire        guard    = s3_norm[3];
    wire        sticky   = s3_norm[2:0] != 3'd0;
    wire        round_up = guard && (sticky || s3_norm[4]);
    /* verilator lint_off UNUSEDSIGNAL */  // bit 23 is the implicit leading one
    wire [24:0] rounded  = {1'b0, s3_norm[27:4]} + {24'd0, round_up};
    /* verilator lint_on UNUSEDSIGNAL */
    wire [8:0]  exp_after = {1'b0, s3_exp} + {8'd0, rounded[24]};
    reg  [31:0] s4_result = 32'd0;
    always @(posedge clk) if (en) begin
        if (s3_special)                s4_result <= s3_special_value;
        else if (s3_flush)             s4_result <= {s3_sign, 31'd0};
        else if (exp_after >= 9'd255)  s4_result <= {s3_sign, 8'hFF, 23'd0};
        else                           s4_result <= {s3_sign, exp_after[7:0], rounded[22:0]};
    end
    assign y = s4_result;
endmodule
