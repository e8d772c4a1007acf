// Association unit (issue 16): for one observation, the squared Mahalanobis distance to every
// landmark of the EKF state store, with the best and second-best landmark and the best one's Psi^-1.
// The arithmetic is that of firmware/slam/ekf_slam.c (innovation_covariance, invert_symmetric3,
// mahalanobis), operation by operation, in the engine's float units (ekf_fp_mul, ekf_fp_add) and a
// divider with the same rounding rules (ekf_fp_div); rtl/ekf/ref/ekf_assoc_ref.h is its C++ model.
//
// The firmware writes one table row per landmark before START (tbl_* port; on the SoC the row's
// words come from the M and NU registers at an ASSOC_LOAD write, models/ekf/README.md): the 3x6
// Jacobian h, the innovation nu (both from its own expected measurement) and a skip flag
// (degenerate prediction). The unit reads Sigma's blocks from the store through the engine's
// read port: the robot block once, then per landmark Sigma(0..2, c..c+2) and Sigma(c..c+2, c..c+2)
// (c = 3 + 3 slot), in assoc_store_traffic() order.
//
// Structure: per landmark a LOAD phase (15 store words from the response FIFO and 22 table words
// into operand registers) and a RUN phase that issues a fixed microprogram (`prog`, built below in
// the firmware's order) in order, one instruction per clock, onto a multiply-add pipeline
// d = C + (+-A) * B (multiplier 3 clocks, then adder 4 clocks, write 9 clocks after issue), with
// a scoreboard that holds an instruction until its operands are written. MUL is C = -0 (x + -0 = x
// exactly), a subtraction is A = the subtrahend negated, B = 1.0 (exact). DIV runs the divider
// alone, CHECK evaluates invert_symmetric3's test, END (pipeline empty) compares Pi with the best.
module ekf_assoc #(
    parameter MAX_LANDMARKS = 100
) (
    input  wire         clk,
    input  wire         rst,
    input  wire         start,
    input  wire [31:0]  cmd_capacity,
    input  wire [31:0]  cmd_size,
    input  wire [95:0]  cmd_q,         // Q diagonal, float32 bit patterns
    output reg          busy,
    output reg          error,         // the last command was refused
    // Table rows: word w of row r at address 32 r + w (words 0..17 h, 18..20 nu, 21 bit 0 skip).
    input  wire         tbl_we,
    input  wire [11:0]  tbl_addr,
    input  wire [31:0]  tbl_data,
    // Store read requests (word index) and their in-order responses (latency >= 1).
    output wire         rd_valid,
    output wire [31:0]  rd_addr,
    input  wire         rd_ready,
    input  wire         resp_valid,
    input  wire [31:0]  resp_data,
    output wire         stall,
    // Results (valid when not busy after a command): slot 0xFFFFFFFF = none.
    output reg  [31:0]  best_slot,
    output reg  [31:0]  best_pi,
    output reg  [31:0]  second_slot,
    output reg  [31:0]  second_pi,
    output wire [287:0] best_psi_inv   // Psi^-1[k][b] at bits (3k + b) * 32
);
    localparam CREDITS = 16;
    localparam [31:0] POS_INF = 32'h7F800000, NONE = 32'hFFFFFFFF;

    // ---------------------------------------------------------------- operand registers
    // 0 +0, 1 -0, 2 1.0, 3..5 Q; 8..28 Sigma block (upper triangle of the 6x6 over columns
    // 0,1,2,c,c+1,c+2); 32..49 h (6 b + p), 50..52 nu; 64..127 temporaries.
    // (integers: the microprogram below is built from them)
    localparam integer R_ZERO = 0, R_NEG0 = 1, R_ONE = 2, R_Q = 3, R_S = 8, R_H = 32, R_NU = 50;
    localparam integer R_SHT = 64, R_PSI = 82, R_COF = 88, R_DET = 91, R_INVDET = 92, R_COF2 = 93, R_INV = 96,
                       R_ROW = 102, R_PI = 105, R_TMP = 106;

    // ---------------------------------------------------------------- microprogram
    localparam OP_MAC = 2'd0, OP_DIV = 2'd1, OP_CHECK = 2'd2, OP_END = 2'd3;
    localparam PROG_WORDS = 256;
    // {op[1:0], neg_a, d[6:0], a[6:0], b[6:0], c[6:0]}
    reg [30:0] prog [0:PROG_WORDS-1];
    integer pc_init, m, b, p, k;

    function integer sreg;  // Sigma block register of (row i, column j) of the 6x6
        input integer i, j;
        integer lo, hi;
        begin
            lo = i < j ? i : j;
            hi = i < j ? j : i;
            sreg = R_S + lo * 6 - (lo * (lo - 1)) / 2 + (hi - lo);
        end
    endfunction
    function integer psireg;  // Psi(a, b), symmetric
        input integer i, j;
        integer lo, hi;
        begin
            lo = i < j ? i : j;
            hi = i < j ? j : i;
            psireg = R_PSI + lo * 3 - (lo * (lo - 1)) / 2 + (hi - lo);
        end
    endfunction
    function integer invreg;  // Psi^-1(a, b), symmetric, same packing
        input integer i, j;
        begin
            invreg = psireg(i, j) - R_PSI + R_INV;
        end
    endfunction
    /* verilator lint_off UNUSEDSIGNAL */  // register numbers are below 128
    function [30:0] ins;
        input [1:0] op;
        input neg;
        input integer d, a, bb, c;
        begin
            ins = {op, neg, d[6:0], a[6:0], bb[6:0], c[6:0]};
        end
    endfunction
    /* verilator lint_on UNUSEDSIGNAL */
    `define EMIT(x) begin prog[pc_init] = x; pc_init = pc_init + 1; end
    // Cofactor d = A0 * B0 - A1 * B1, as the firmware: two rounded products, then their difference.
    task cofactor;
        input integer d, a0, b0, a1, b1, t;
        begin
            `EMIT(ins(OP_MAC, 1'b0, t, a0, b0, R_NEG0))
            `EMIT(ins(OP_MAC, 1'b0, t + 1, a1, b1, R_NEG0))
            `EMIT(ins(OP_MAC, 1'b1, d, t + 1, R_ONE, t))
        end
    endtask

    initial begin
        for (pc_init = 0; pc_init < PROG_WORDS; pc_init = pc_init + 1) prog[pc_init] = 31'd0;
        pc_init = 0;
        // sht[m][b] = sum_p Sigma(m, p) h[b][p], from +0, the 18 sums interleaved.
        for (p = 0; p < 6; p = p + 1)
            for (m = 0; m < 6; m = m + 1)
                for (b = 0; b < 3; b = b + 1)
                    `EMIT(ins(OP_MAC, 1'b0, R_SHT + m * 3 + b, sreg(m, p), R_H + b * 6 + p,
                              p == 0 ? R_ZERO : R_SHT + m * 3 + b))
        // psi[a][b] = sum_m h[a][m] sht[m][b] for a <= b, from +0; then the diagonal + Q.
        for (m = 0; m < 6; m = m + 1)
            for (k = 0; k < 9; k = k + 1)
                if (k / 3 <= k % 3)
                    `EMIT(ins(OP_MAC, 1'b0, psireg(k / 3, k % 3), R_H + (k / 3) * 6 + m, R_SHT + m * 3 + k % 3,
                              m == 0 ? R_ZERO : psireg(k / 3, k % 3)))
        for (k = 0; k < 3; k = k + 1)
            `EMIT(ins(OP_MAC, 1'b0, psireg(k, k), R_Q + k, R_ONE, psireg(k, k)))
        // invert_symmetric3: c00, c01, c02, det, the check, 1 / det, c11, c12, c22, the inverse.
        cofactor(R_COF + 0, psireg(1, 1), psireg(2, 2), psireg(1, 2), psireg(2, 1), R_TMP + 0);
        cofactor(R_COF + 1, psireg(1, 2), psireg(2, 0), psireg(1, 0), psireg(2, 2), R_TMP + 2);
        cofactor(R_COF + 2, psireg(1, 0), psireg(2, 1), psireg(1, 1), psireg(2, 0), R_TMP + 4);
        `EMIT(ins(OP_MAC, 1'b0, R_TMP + 6, psireg(0, 0), R_COF + 0, R_NEG0))
        `EMIT(ins(OP_MAC, 1'b0, R_TMP + 7, psireg(0, 1), R_COF + 1, R_TMP + 6))
        `EMIT(ins(OP_MAC, 1'b0, R_DET, psireg(0, 2), R_COF + 2, R_TMP + 7))
        `EMIT(ins(OP_CHECK, 1'b0, 0, R_DET, psireg(0, 0), 0))
        `EMIT(ins(OP_DIV, 1'b0, R_INVDET, R_ONE, R_DET, 0))
        cofactor(R_COF2 + 0, psireg(0, 0), psireg(2, 2), psireg(0, 2), psireg(2, 0), R_TMP + 8);
        cofactor(R_COF2 + 1, psireg(0, 2), psireg(1, 0), psireg(0, 0), psireg(1, 2), R_TMP + 10);
        cofactor(R_COF2 + 2, psireg(0, 0), psireg(1, 1), psireg(0, 1), psireg(1, 0), R_TMP + 12);
        `EMIT(ins(OP_MAC, 1'b0, invreg(0, 0), R_COF + 0, R_INVDET, R_NEG0))
        `EMIT(ins(OP_MAC, 1'b0, invreg(0, 1), R_COF + 1, R_INVDET, R_NEG0))
        `EMIT(ins(OP_MAC, 1'b0, invreg(0, 2), R_COF + 2, R_INVDET, R_NEG0))
        `EMIT(ins(OP_MAC, 1'b0, invreg(1, 1), R_COF2 + 0, R_INVDET, R_NEG0))
        `EMIT(ins(OP_MAC, 1'b0, invreg(1, 2), R_COF2 + 1, R_INVDET, R_NEG0))
        `EMIT(ins(OP_MAC, 1'b0, invreg(2, 2), R_COF2 + 2, R_INVDET, R_NEG0))
        // Pi = sum_a nu[a] (sum_b Psi^-1[a][b] nu[b]), each sum from +0.
        for (b = 0; b < 3; b = b + 1)
            for (k = 0; k < 3; k = k + 1)
                `EMIT(ins(OP_MAC, 1'b0, R_ROW + k, invreg(k, b), R_NU + b, b == 0 ? R_ZERO : R_ROW + k))
        for (k = 0; k < 3; k = k + 1)
            `EMIT(ins(OP_MAC, 1'b0, R_PI, R_NU + k, R_ROW + k, k == 0 ? R_ZERO : R_PI))
        `EMIT(ins(OP_END, 1'b0, 0, 0, 0, 0))
    end
    `undef EMIT

    // ---------------------------------------------------------------- command
    wire [15:0] cap_mod3  = cmd_capacity[15:0] % 16'd3;
    wire [15:0] size_mod3 = cmd_size[15:0] % 16'd3;
    wire cmd_ok = cmd_capacity >= 32'd3 && cmd_capacity <= 32'd65535 && cap_mod3 == 16'd0 &&
                  cmd_size >= 32'd3 && cmd_size <= cmd_capacity && size_mod3 == 16'd0 &&
                  cmd_size <= 32'd3 + 32'd3 * MAX_LANDMARKS;
    wire accept_cmd = start && !busy && cmd_ok;
    reg [15:0] cap = 16'd3;
    reg [6:0]  landmarks = 7'd0;
    /* verilator lint_off UNUSEDSIGNAL */  // at most MAX_LANDMARKS (checked by cmd_ok)
    wire [9:0] landmarks_in = (cmd_size[9:0] - 10'd3) / 10'd3;
    /* verilator lint_on UNUSEDSIGNAL */
    reg [31:0] q_reg [0:2];
    integer ci;
    always @(posedge clk) if (accept_cmd) begin
        cap <= cmd_capacity[15:0];
        landmarks <= landmarks_in[6:0];
        for (ci = 0; ci < 3; ci = ci + 1) q_reg[ci] <= cmd_q[ci * 32 +: 32];
    end

    // Word of Sigma(lo, hi), lo <= hi: cap + lo*cap - lo*(lo-1)/2 + (hi - lo).
    function [31:0] sigma_word;
        input [15:0] d;
        input [9:0]  lo;
        input [9:0]  hi;
        /* verilator lint_off UNUSEDSIGNAL */  // lo*(lo-1) is even
        reg [19:0] triangle;
        /* verilator lint_on UNUSEDSIGNAL */
        begin
            triangle = {10'd0, lo} * ({10'd0, lo} - 20'd1);
            sigma_word = {16'd0, d} + {6'd0, lo} * {16'd0, d} - {13'd0, triangle[19:1]} + {22'd0, hi} - {22'd0, lo};
        end
    endfunction

    // ---------------------------------------------------------------- reader
    // Word k of a landmark's 15: Sigma(k / 3, c + k % 3) for k < 9, then rows c, c+1, c+2 of the
    // landmark block; the robot block first: (0,0) (0,1) (0,2) (1,1) (1,2) (2,2).
    reg        r_active = 1'b0;
    reg        r_robot = 1'b0;
    reg [6:0]  r_slot = 7'd0;
    reg [3:0]  r_k = 4'd0;
    reg [4:0]  credit_used = 5'd0;
    wire       pop;
    reg [9:0]  rd_lo, rd_hi;
    wire [9:0] r_col = {3'd0, r_slot} * 10'd3 + 10'd3;
    always @* begin
        if (r_robot) begin
            case (r_k)
                4'd0: begin rd_lo = 10'd0; rd_hi = 10'd0; end
                4'd1: begin rd_lo = 10'd0; rd_hi = 10'd1; end
                4'd2: begin rd_lo = 10'd0; rd_hi = 10'd2; end
                4'd3: begin rd_lo = 10'd1; rd_hi = 10'd1; end
                4'd4: begin rd_lo = 10'd1; rd_hi = 10'd2; end
                default: begin rd_lo = 10'd2; rd_hi = 10'd2; end
            endcase
        end else if (r_k < 4'd9) begin
            rd_lo = {6'd0, r_k} / 10'd3;
            rd_hi = r_col + {6'd0, r_k} % 10'd3;
        end else if (r_k < 4'd12) begin
            rd_lo = r_col;
            rd_hi = r_col + {6'd0, r_k} - 10'd9;
        end else if (r_k < 4'd14) begin
            rd_lo = r_col + 10'd1;
            rd_hi = r_col + {6'd0, r_k} - 10'd11;
        end else begin
            rd_lo = r_col + 10'd2;
            rd_hi = r_col + 10'd2;
        end
    end
    assign rd_valid = busy && r_active && credit_used < CREDITS;
    assign rd_addr  = sigma_word(cap, rd_lo, rd_hi);
    wire rd_accept = rd_valid && rd_ready;
    always @(posedge clk) begin
        if (rst) r_active <= 1'b0;
        else if (accept_cmd) begin
            r_active <= cmd_size != 32'd3;
            r_robot  <= 1'b1;
            r_slot   <= 7'd0;
            r_k      <= 4'd0;
        end else if (rd_accept) begin
            if (r_robot) begin
                if (r_k == 4'd5) begin r_robot <= 1'b0; r_k <= 4'd0; end
                else r_k <= r_k + 4'd1;
            end else if (r_k != 4'd14) r_k <= r_k + 4'd1;
            else begin
                r_k <= 4'd0;
                r_slot <= r_slot + 1;
                if (r_slot + 1 == landmarks) r_active <= 1'b0;
            end
        end
    end
    always @(posedge clk) begin
        if (rst || accept_cmd) credit_used <= 5'd0;
        else credit_used <= credit_used + {4'd0, rd_accept} - {4'd0, pop};
    end

    // ---------------------------------------------------------------- response FIFO
    reg [31:0] fifo_mem [0:CREDITS-1];
    reg [3:0]  fifo_wr = 4'd0, fifo_rd = 4'd0;
    reg [4:0]  fifo_count = 5'd0;
    wire [31:0] fifo_head = fifo_mem[fifo_rd];
    always @(posedge clk) begin
        if (resp_valid) fifo_mem[fifo_wr] <= resp_data;
        if (rst || accept_cmd) begin
            fifo_wr <= 4'd0;
            fifo_rd <= 4'd0;
            fifo_count <= 5'd0;
        end else begin
            if (resp_valid) fifo_wr <= fifo_wr + 4'd1;
            if (pop) fifo_rd <= fifo_rd + 4'd1;
            fifo_count <= fifo_count + {4'd0, resp_valid} - {4'd0, pop};
        end
    end

    // ---------------------------------------------------------------- table
    localparam ST_ROBOT = 3'd0, ST_LOAD = 3'd1, ST_RUN = 3'd2, ST_DIV = 3'd3, ST_FINISH = 3'd4;
    reg [2:0]  state = ST_ROBOT;
    reg [6:0]  slot = 7'd0;
    reg [4:0]  load_word = 5'd0;   // table word requested this clock (0..21), 22 = all requested
    reg [3:0]  load_pop = 4'd0;    // store words taken (robot: 0..6, landmark: 0..15)
    wire [31:0] tbl_q;
    wire load_reading = state == ST_LOAD && load_word < 5'd22;
    ekf_ram #(.AW(12)) table_ram (.clk(clk), .we(tbl_we), .waddr(tbl_addr), .wdata(tbl_data),
                                  .re(load_reading), .raddr({slot, load_word}), .q(tbl_q));

    // ---------------------------------------------------------------- registers
    reg [31:0] s_reg [0:20];
    reg [31:0] t_reg [0:21];
    reg [31:0] r_reg [0:63];
    /* verilator lint_off UNUSEDSIGNAL */  // offsets into the smaller banks
    function [31:0] operand;
        input [6:0] a;
        reg [6:0] off_q, off_s, off_t;
        begin
            off_q = a - 7'd3;
            off_s = a - 7'd8;
            off_t = a - 7'd32;
            if (a == 7'd0) operand = 32'h00000000;
            else if (a == 7'd1) operand = 32'h80000000;
            else if (a == 7'd2) operand = 32'h3F800000;
            else if (a < 7'd8) operand = a < 7'd6 ? q_reg[off_q[1:0]] : 32'd0;
            else if (a < 7'd32) operand = a < 7'd29 ? s_reg[off_s[4:0]] : 32'd0;
            else if (a < 7'd64) operand = a < 7'd54 ? t_reg[off_t[4:0]] : 32'd0;
            else operand = r_reg[a[5:0]];
        end
    endfunction
    /* verilator lint_on UNUSEDSIGNAL */
    // Register of the k-th store word of a landmark / of the robot block.
    function [4:0] landmark_sreg;
        input [3:0] kk;
        begin
            case (kk)
                4'd0: landmark_sreg = 5'd3;   4'd1: landmark_sreg = 5'd4;   4'd2: landmark_sreg = 5'd5;
                4'd3: landmark_sreg = 5'd8;   4'd4: landmark_sreg = 5'd9;   4'd5: landmark_sreg = 5'd10;
                4'd6: landmark_sreg = 5'd12;  4'd7: landmark_sreg = 5'd13;  4'd8: landmark_sreg = 5'd14;
                4'd9: landmark_sreg = 5'd15;  4'd10: landmark_sreg = 5'd16; 4'd11: landmark_sreg = 5'd17;
                4'd12: landmark_sreg = 5'd18; 4'd13: landmark_sreg = 5'd19; default: landmark_sreg = 5'd20;
            endcase
        end
    endfunction
    function [4:0] robot_sreg;
        input [3:0] kk;
        begin
            case (kk)
                4'd0: robot_sreg = 5'd0; 4'd1: robot_sreg = 5'd1; 4'd2: robot_sreg = 5'd2;
                4'd3: robot_sreg = 5'd6; 4'd4: robot_sreg = 5'd7; default: robot_sreg = 5'd11;
            endcase
        end
    endfunction

    // ---------------------------------------------------------------- issue
    reg  [7:0]  pc = 8'd0;
    wire [30:0] insn = prog[pc];
    wire [1:0]  i_op = insn[30:29];
    wire        i_neg = insn[28];
    wire [6:0]  i_d = insn[27:21], i_a = insn[20:14], i_b = insn[13:7];
    reg  [63:0] pending = 64'd0;     // temporaries written by an instruction in flight
    function is_pending;
        input [63:0] mask;
        input [6:0]  r;
        begin
            is_pending = r[6] && mask[r[5:0]];
        end
    endfunction
    wire [6:0] c_field = insn[6:0];
    wire srcs_ready = !is_pending(pending, i_a) && !is_pending(pending, i_b) &&
                      (i_op != OP_MAC || (!is_pending(pending, c_field) && !is_pending(pending, i_d)));
    wire pipe_empty = pending == 64'd0;
    wire can_issue = state == ST_RUN && srcs_ready && (i_op == OP_MAC || i_op == OP_CHECK || pipe_empty);
    wire issue_mac = can_issue && i_op == OP_MAC;
    wire [31:0] op_a = operand(i_a), op_b = operand(i_b), op_c = operand(c_field);

    // ---------------------------------------------------------------- multiply-add pipeline
    reg        s1_valid = 1'b0;
    reg [5:0]  s1_d = 6'd0;
    reg [31:0] s1_a = 32'd0, s1_b = 32'd0, s1_c = 32'd0;
    always @(posedge clk) begin
        s1_valid <= issue_mac;
        s1_d <= i_d[5:0];
        s1_a <= {op_a[31] ^ i_neg, op_a[30:0]};
        s1_b <= op_b;
        s1_c <= op_c;
    end
    wire [31:0] product, sum;
    reg  [31:0] c_delay [0:2];
    reg  [6:0]  tag_valid = 7'd0;
    reg  [5:0]  tag_d [0:6];
    integer di;
    always @(posedge clk) begin
        c_delay[0] <= s1_c;
        c_delay[1] <= c_delay[0];
        c_delay[2] <= c_delay[1];
        tag_valid <= {tag_valid[5:0], s1_valid};
        tag_d[0] <= s1_d;
        for (di = 1; di < 7; di = di + 1) tag_d[di] <= tag_d[di - 1];
    end
    ekf_fp_mul mul (.clk(clk), .en(1'b1), .a(s1_a), .b(s1_b), .y(product));
    ekf_fp_add add (.clk(clk), .en(1'b1), .a(c_delay[2]), .b(product), .y(sum));
    wire wb_valid = tag_valid[6];
    wire [5:0] wb_d = tag_d[6];

    // ---------------------------------------------------------------- divider
    wire [31:0] quotient;
    wire        div_done;
    ekf_fp_div div (.clk(clk), .rst(rst || accept_cmd), .start(can_issue && i_op == OP_DIV),
                    .a(op_a), .b(op_b), .y(quotient), .done(div_done));

    // ---------------------------------------------------------------- compare Pi < x (IEEE, no NaN)
    function less_than;
        input [31:0] x, y;
        reg x_nan, y_nan, both_zero;
        begin
            x_nan = x[30:23] == 8'hFF && x[22:0] != 23'd0;
            y_nan = y[30:23] == 8'hFF && y[22:0] != 23'd0;
            both_zero = x[30:0] == 31'd0 && y[30:0] == 31'd0;
            if (x_nan || y_nan || both_zero) less_than = 1'b0;
            else if (x[31] != y[31]) less_than = x[31];
            else if (x[31]) less_than = x[30:0] > y[30:0];
            else less_than = x[30:0] < y[30:0];
        end
    endfunction

    // ---------------------------------------------------------------- sequencer
    reg        invertible = 1'b0;
    reg [31:0] best_inv [0:5];
    reg [1:0]  busy_clocks = 2'd0;
    wire need_pop = (state == ST_ROBOT && load_pop < 4'd6) || (state == ST_LOAD && load_pop < 4'd15);
    assign pop = busy && need_pop && fifo_count != 5'd0;
    // A clock an ideal memory would not cost: the robot block's next word has not arrived (after
    // the two clocks its first word takes), or a landmark's table words are in but its store words
    // are not (the 23 clocks of the table read hide up to 8 clocks of store latency).
    assign stall = busy && ((state == ST_ROBOT && busy_clocks == 2'd2 && fifo_count == 5'd0) ||
                            (state == ST_LOAD && load_word == 5'd22 && load_pop != 4'd15));
    wire pi_ok = invertible && !t_reg[21][0];
    // Temporaries of Pi and Psi^-1 (R_PI, R_INV) in r_reg.
    localparam [5:0] PI_INDEX = 6'd41, INV_INDEX = 6'd32;
    wire [31:0] pi = r_reg[PI_INDEX];

    integer ri;
    always @(posedge clk) begin
        if (wb_valid) r_reg[wb_d] <= sum;
        if (state == ST_DIV && div_done) r_reg[i_d[5:0]] <= quotient;
        if (rst) begin
            busy <= 1'b0;
            error <= 1'b0;
            pending <= 64'd0;
        end else if (start && !busy) begin
            busy <= cmd_ok;
            error <= !cmd_ok;
            busy_clocks <= 2'd0;
            state <= cmd_size == 32'd3 ? ST_FINISH : ST_ROBOT;
            slot <= 7'd0;
            load_pop <= 4'd0;
            load_word <= 5'd0;
            pc <= 8'd0;
            pending <= 64'd0;
            if (cmd_ok) begin
                best_slot <= NONE;
                best_pi <= POS_INF;
                second_slot <= NONE;
                second_pi <= POS_INF;
            end
        end else if (busy) begin
            if (busy_clocks != 2'd2) busy_clocks <= busy_clocks + 2'd1;
            pending <= (pending & ~(wb_valid ? (64'd1 << wb_d) : 64'd0)) |
                       (issue_mac ? (64'd1 << i_d[5:0]) : 64'd0);
            case (state)
                ST_ROBOT:
                    if (pop) begin
                        s_reg[robot_sreg(load_pop)] <= fifo_head;
                        if (load_pop == 4'd5) begin
                            state <= ST_LOAD;
                            load_pop <= 4'd0;
                        end else load_pop <= load_pop + 4'd1;
                    end
                ST_LOAD: begin
                    if (pop) begin
                        s_reg[landmark_sreg(load_pop)] <= fifo_head;
                        load_pop <= load_pop + 4'd1;
                    end
                    // The RAM answers the clock after the request.
                    if (load_word != 5'd0) t_reg[load_word - 5'd1] <= tbl_q;
                    if (load_word != 5'd22) load_word <= load_word + 5'd1;
                    else if (load_pop == 4'd15) begin
                        state <= ST_RUN;
                        pc <= 8'd0;
                    end
                end
                ST_RUN:
                    if (can_issue) begin
                        case (i_op)
                            OP_MAC: pc <= pc + 8'd1;
                            OP_CHECK: begin
                                // det > 0, finite, and Psi(0,0) > 0 (a zero reads as not > 0).
                                invertible <= !op_a[31] && op_a[30:23] != 8'd0 && op_a[30:23] != 8'hFF &&
                                              !op_b[31] && op_b[30:23] != 8'd0 &&
                                              !(op_b[30:23] == 8'hFF && op_b[22:0] != 23'd0);
                                pc <= pc + 8'd1;
                            end
                            OP_DIV: state <= ST_DIV;
                            default: begin  // OP_END
                                if (pi_ok && less_than(pi, best_pi)) begin
                                    second_slot <= best_slot;
                                    second_pi <= best_pi;
                                    best_slot <= {25'd0, slot};
                                    best_pi <= pi;
                                    for (ri = 0; ri < 6; ri = ri + 1) best_inv[ri] <= r_reg[INV_INDEX + ri[5:0]];
                                end else if (pi_ok && less_than(pi, second_pi)) begin
                                    second_slot <= {25'd0, slot};
                                    second_pi <= pi;
                                end
                                if (slot + 1 == landmarks) state <= ST_FINISH;
                                else begin
                                    state <= ST_LOAD;
                                    slot <= slot + 1;
                                    load_pop <= 4'd0;
                                    load_word <= 5'd0;
                                end
                            end
                        endcase
                    end
                ST_DIV:
                    if (div_done) begin
                        state <= ST_RUN;
                        pc <= pc + 8'd1;
                    end
                default: busy <= 1'b0;  // ST_FINISH
            endcase
        end
    end

    assign best_psi_inv = {best_inv[5], best_inv[4], best_inv[2],
                           best_inv[4], best_inv[3], best_inv[1],
                           best_inv[2], best_inv[1], best_inv[0]};

    integer ii;
    initial begin
        for (ii = 0; ii < 3; ii = ii + 1) q_reg[ii] = 32'd0;
        for (ii = 0; ii < 21; ii = ii + 1) s_reg[ii] = 32'd0;
        for (ii = 0; ii < 22; ii = ii + 1) t_reg[ii] = 32'd0;
        for (ii = 0; ii < 64; ii = ii + 1) r_reg[ii] = 32'd0;
        for (ii = 0; ii < 6; ii = ii + 1) best_inv[ii] = 32'd0;
        for (ii = 0; ii < CREDITS; ii = ii + 1) fifo_mem[ii] = 32'd0;
        for (ii = 0; ii < 3; ii = ii + 1) c_delay[ii] = 32'd0;
        for (ii = 0; ii < 7; ii = ii + 1) tag_d[ii] = 6'd0;
        best_slot = 32'hFFFFFFFF;
        second_slot = 32'hFFFFFFFF;
        best_pi = 32'h7F800000;
        second_pi = 32'h7F800000;
        busy = 1'b0;
        error = 1'b0;
    end
endmodule
