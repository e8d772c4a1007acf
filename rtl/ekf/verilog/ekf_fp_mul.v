// Pipelined binary32 multiplier, 3 stages (y is valid 3 enabled clocks after a, b), the rules of
// rtl/ekf/engine/ekf_engine.h: round to nearest even, subnormal inputs read as zero, subnormal
// results flushed to zero of their sign after rounding, any NaN / inf * 0 give 0x7FC00000.
// `en` freezes every stage (the engine stalls its whole datapath at once).
module ekf_fp_mul (
    input  wire        clk,
    input  wire        en,
    input  wire [31:0] a,
    input  wire [31:0] b,
    output wire [31:0] y
);
    // ---- stage 1: classify, 24 x 24 product ----
    wire a_zero = a[30:23] == 8'd0;
    wire b_zero = b[30:23] == 8'd0;
    wire a_max  = a[30:23] == 8'hFF;
    wire b_max  = b[30:23] == 8'hFF;
    wire a_nan  = a_max && a[22:0] != 23'd0;
    wire b_nan  = b_max && b[22:0] != 23'd0;
    wire a_inf  = a_max && a[22:0] == 23'd0;
    wire b_inf  = b_max && b[22:0] == 23'd0;
    wire sign   = a[31] ^ b[31];
    wire is_nan = a_nan || b_nan || (a_inf && b_zero) || (b_inf && a_zero);

    reg        s1_special = 1'b0;
    reg [31:0] s1_special_value = 32'd0;
    reg        s1_sign = 1'b0;
    reg [9:0]  s1_exp_sum = 10'd0;
    reg [47:0] s1_product = 48'd0;
    always @(posedge clk) if (en) begin
        s1_special <= is_nan || a_inf || b_inf || a_zero || b_zero;
        if (is_nan)              s1_special_value <= 32'h7FC00000;
        else if (a_inf || b_inf) s1_special_value <= {sign, 8'hFF, 23'd0};
        else                     s1_special_value <= {sign, 31'd0};
        s1_sign    <= sign;
        s1_exp_sum <= {2'b00, a[30:23]} + {2'b00, b[30:23]};
        s1_product <= {24'd0, 1'b1, a[22:0]} * {24'd0, 1'b1, b[22:0]};
    end

    // ---- stage 2: normalise (leading one to bit 47), rounding decision ----
    wire [47:0] normalised = s1_product[47] ? s1_product : {s1_product[46:0], 1'b0};
    // Biased exponent of the leading bit: ea + eb - 127 (+1 when the product reached bit 47).
    wire signed [11:0] biased = $signed({2'b00, s1_exp_sum}) - 12'sd127 + {11'd0, s1_product[47]};
    wire normal_range = biased >= 12'sd1;
    wire at_zero      = biased == 12'sd0;  // below 2^-126: only a round-up to 2^-126 survives
    // At biased 0 the quantum is the subnormal one (2^-149): one fraction bit fewer.
    wire [23:0] kept   = normal_range ? normalised[47:24] : {1'b0, normalised[47:25]};
    wire        guard  = normal_range ? normalised[23] : normalised[24];
    wire        sticky = normal_range ? (normalised[22:0] != 23'd0) : (normalised[23:0] != 24'd0);

    reg        s2_special = 1'b0;
    reg [31:0] s2_special_value = 32'd0;
    reg        s2_sign = 1'b0;
    reg        s2_normal = 1'b0;
    reg        s2_at_zero = 1'b0;
    reg [7:0]  s2_exp = 8'd0;
    reg        s2_overflow = 1'b0;
    reg [23:0] s2_kept = 24'd0;
    reg        s2_round_up = 1'b0;
    always @(posedge clk) if (en) begin
        s2_special       <= s1_special;
        s2_special_value <= s1_special_value;
        s2_sign          <= s1_sign;
        s2_normal        <= normal_range;
        s2_at_zero       <= at_zero;
        s2_overflow      <= biased >= 12'sd255;
        s2_exp           <= biased[7:0];
        s2_kept          <= kept;
        s2_round_up      <= guard && (sticky || kept[0]);
    end

    // ---- stage 3: round, pack ----
    wire [24:0] rounded = {1'b0, s2_kept} + {24'd0, s2_round_up};
    wire [8:0]  exp_after = {1'b0, s2_exp} + {8'd0, rounded[24]};
    reg  [31:0] s3_result = 32'd0;
    always @(posedge clk) if (en) begin
        if (s2_special)
            s3_result <= s2_special_value;
        else if (s2_normal) begin
            if (s2_overflow || exp_after >= 9'd255) s3_result <= {s2_sign, 8'hFF, 23'd0};
            else                                   s3_result <= {s2_sign, exp_after[7:0], rounded[22:0]};
        end else if (s2_at_zero && rounded[23])
            s3_result <= {s2_sign, 8'd1, 23'd0};
        else
            s3_result <= {s2_sign, 31'd0};
    end
    assign y = s3_result;
endmodule
